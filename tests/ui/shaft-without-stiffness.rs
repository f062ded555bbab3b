gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param c = 1.0;
        input tq;
        body a { inertia: j }
        shaft s: a -> ground { damping: c } //~ ERROR
        torque tq -> a;
    }
}
fn main() {}
