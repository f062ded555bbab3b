gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        input tq;
        body a { inertia: j }
        body b { inertia: j }
        shaft s1: a -> b { stiffness: k }
        shaft s2: a -> b { stiffness: k }
        torque tq -> a;
        output twist = deflection(s2);
        output spin = angle(b); //~ ERROR
    }
}
fn main() {}
