gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        input tq;
        body hub { inertia: j }
        chain shaft[N = 8]: hub -> free { inertia: j / N, stifness: k } //~ ERROR
        torque tq -> hub;
    }
}
fn main() {}
