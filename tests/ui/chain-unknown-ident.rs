// An unknown name in a chain's value is reported once, not once per lump.
gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param k = 10.0;
        input tq;
        body hub { inertia: j }
        chain shaft[N = 50]: hub -> ground { inertia: j_shaft / N, stiffness: k } //~ ERROR
        torque tq -> hub;
    }
}
fn main() {}
