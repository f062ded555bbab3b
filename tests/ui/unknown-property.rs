gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        input tq;
        body a { inertia: j }
        shaft s: a -> ground { stifness: k } //~ ERROR
        torque tq -> a;
    }
}
fn main() {}
