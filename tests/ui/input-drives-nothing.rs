gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        input tq;
        input load; //~ ERROR
        body a { inertia: j }
        torque tq -> a;
    }
}
fn main() {}
