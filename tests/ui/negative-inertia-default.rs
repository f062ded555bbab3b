gearbox::gear_train! {
    pub train t {
        param j = -1.0; //~ ERROR
        input tq;
        body a { inertia: j }
        torque tq -> a;
    }
}
fn main() {}
