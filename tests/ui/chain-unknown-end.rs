gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        input tq;
        body hub { inertia: j }
        body tip { inertia: j }
        chain shaft[N = 8]: hub -> tpi { inertia: j / N, stiffness: k } //~ ERROR
        torque tq -> hub;
    }
}
fn main() {}
