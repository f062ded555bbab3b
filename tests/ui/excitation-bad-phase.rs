gearbox::gear_train! {
    pub train t {
        param j1 = 0.01;
        param j2 = 0.04;
        param r1 = 0.02;
        param r2 = 0.04;
        param k = 1.0e8;
        param eps = 0.1;
        input tq;
        body a { inertia: j1 }
        body b { inertia: j2 }
        mesh m: a(r1) -> b(r2) { teeth: 20.0 -> 40.0, compliant { stiffness: k, variation: |phi| 1.0 + eps * phi.cos(), phase: time } } //~ ERROR
        torque tq -> a;
    }
}
fn main() {}
