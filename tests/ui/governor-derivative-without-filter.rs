gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param w = 10.0;
        body hub { inertia: j }
        governor gov: hub { reference: w, kp: 2.0, ki: 1.0, kd: 0.5 } //~ ERROR
    }
}
fn main() {}
