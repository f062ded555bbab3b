gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        param n_seg = 20.0;
        input tq;
        body hub { inertia: j }
        chain a[N = n_seg]: hub -> ground { inertia: j / N, stiffness: k } //~ ERROR
        chain b[2 * 5]: hub -> free { inertia: j, stiffness: k } //~ ERROR
        chain c[12.0]: hub -> free { inertia: j, stiffness: k } //~ ERROR
        torque tq -> hub;
    }
}
fn main() {}
