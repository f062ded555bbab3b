gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param w = 10.0;
        param kp = -2.0; //~ ERROR
        body hub { inertia: j }
        governor gov: hub { reference: w, kp: kp, ki: 1.0 }
    }
}
fn main() {}
