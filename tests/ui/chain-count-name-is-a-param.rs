gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        param n = 3.0;
        input tq;
        body hub { inertia: j }
        chain shaft[n = 10]: hub -> ground { inertia: j / n, stiffness: k } //~ ERROR
        torque tq -> hub;
    }
}
fn main() {}
