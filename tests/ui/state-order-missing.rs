gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        input tq;
        body a { inertia: j }
        body b { inertia: j }
        shaft s: a -> b { stiffness: k }
        torque tq -> a;
        variant default { states [speed(a), speed(b)] } //~ ERROR
    }
}
fn main() {}
