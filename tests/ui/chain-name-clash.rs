gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        input tq;
        body hub { inertia: j }
        body shaft_2 { inertia: j }
        shaft shaft_s3: hub -> ground { stiffness: k }
        chain shaft[N = 4]: hub -> free { inertia: j, stiffness: k } //~ 2 ERRORS: two clashes
        chain shaft[N = 3]: hub -> free { inertia: j, stiffness: k } //~ ERROR
        torque tq -> hub;
    }
}
fn main() {}
