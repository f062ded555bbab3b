gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param r = 0.1;
        input tq;
        body a { inertia: j }
        body b { inertia: j }
        mesh m: a(r.tanh()) -> b(r); //~ ERROR
        torque tq -> a;
    }
}
fn main() {}
