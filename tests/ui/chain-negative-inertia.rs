gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        input tq;
        body hub { inertia: j }
        chain shaft[N = 10]: hub -> ground { inertia: j * (5 - N), stiffness: k } //~ ERROR
        torque tq -> hub;
    }
}
fn main() {}
