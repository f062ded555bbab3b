gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        input tq;
        body a { inertia: j }
        friction stick: a = |w| w > 0.0; //~ ERROR
        torque tq -> a;
    }
}
fn main() {}
