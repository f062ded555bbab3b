gearbox::gear_train! {
    pub train t { //~ ERROR
        param j = 1.0;
        param k = 10.0;
        body a { inertia: j }
        shaft s: a -> ground { stiffness: k }
    }
}
fn main() {}
