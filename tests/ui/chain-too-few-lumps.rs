gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        input tq;
        body hub { inertia: j }
        chain none[N = 0]: hub -> ground { inertia: j, stiffness: k } //~ ERROR
        chain one[1]: hub -> free { inertia: j, stiffness: k } //~ ERROR
        torque tq -> hub;
    }
}
fn main() {}
