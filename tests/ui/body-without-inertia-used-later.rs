// A body without its inertia is still a body: its uses below are not reported.
gearbox::gear_train! {
    pub train t {
        param j1 = 1.0;
        param r1 = 0.02;
        param r2 = 0.04;
        param k = 100.0;
        param c = 0.1;
        input tq;
        body a { inertia: j1 }
        body d { } //~ ERROR
        mesh m: a(r1) -> d(r2);
        friction drag: d = |w| c * w;
        damper dd: d -> ground { damping: c }
        torque tq -> a;
    }
}
fn main() {}
