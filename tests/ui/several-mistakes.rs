// Four independent mistakes, all reported in one build; the code below that uses the
// train's types gets no follow-on errors thanks to the stubs.
gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        input tq;
        body a { inertia: j }
        body a { inertia: j } //~ ERROR
        shaft s: a -> gear9 { stiffness: k } //~ ERROR
        damper d: a -> ground { damping: c } //~ ERROR
        mesh m: a(k) -> a(k); //~ ERROR
        torque tq -> a;
    }
}

fn main() {
    let p = t::Params::default();
    let _ = (p.j, p.k, t::Default);
}
