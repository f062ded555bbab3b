gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        param w = 10.0;
        body hub { inertia: j }
        governor gov: hubb { reference: w, kp: 2.0, ki: 1.0 } //~ ERROR
    }
}
fn main() {}
