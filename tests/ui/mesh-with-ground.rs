gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param r = 0.1;
        input tq;
        body a { inertia: j }
        mesh m: a(r) -> ground(r); //~ ERROR
        torque tq -> a;
    }
}
fn main() {}
