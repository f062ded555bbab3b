gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param r1 = 0.1;
        param r2 = 0.2;
        param r3 = 0.3;
        input tq;
        body a { inertia: j }
        body b { inertia: j }
        body c { inertia: j }
        mesh ab: a(r1) -> b(r2);
        mesh bc: b(r2) -> c(r3);
        mesh ca: c(r1) -> a(r3); //~ ERROR
        torque tq -> a;
    }
}
fn main() {}
