gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param c3 = 1.5;
        param beta = 5.0;
        input tq;
        body a { inertia: j }
        friction oil: a = |w| c3 * w + betta * w.powi(3); //~ ERROR
        torque tq -> a;
    }
}
fn main() {}
