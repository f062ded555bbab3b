gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        input tq;
        body a { inertia: j }
        body b { inertia: j }
        shaft s0: a -> ground { stiffness: k }
        shaft s1: a -> b { stiffness: k }
        shaft s2: a -> b { stiffness: k }
        torque tq -> a;
        variant default { states [speed(a), speed(b), deflection(s1), deflection(s2)] } //~ ERROR
    }
}
fn main() {}
