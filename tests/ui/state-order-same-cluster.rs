gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        param r = 0.1;
        input tq;
        body a { inertia: j }
        body b { inertia: j }
        body c { inertia: j }
        shaft s: a -> b { stiffness: k }
        mesh m: b(r) -> c(r);
        torque tq -> a;
        variant rigid { states [speed(a), speed(b), speed(c), deflection(s)] } //~ ERROR
    }
}
fn main() {}
