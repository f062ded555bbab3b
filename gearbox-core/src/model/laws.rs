//! The declared laws evaluated one by one, to name the one that is not finite.

/// One declared law (a friction law of its sliding speed, a spring law of its deflection)
/// evaluated at a state: its argument, its value and its slope there (the derivative by
/// its argument, exact by a dual number). What [`Model::laws`](super::Model::laws)
/// returns, so an analysis that meets a NaN or ∞ can say which law gave it.
#[derive(Clone, Debug, PartialEq)]
pub struct LawValue {
    /// `"friction law"` or `"spring law"`.
    pub kind: &'static str,
    /// The element's declared name.
    pub name: &'static str,
    /// The law as declared (`c*(w/w_eps).tanh()`).
    pub text: &'static str,
    /// Its argument's name in the law (`w`, `d`).
    pub var: &'static str,
    /// What the argument is (`speed(wheel)`, `deflection(spring)`).
    pub argument: &'static str,
    /// The argument's value at the state.
    pub at: f64,
    /// The law's value there.
    pub value: f64,
    /// Its derivative by the argument there.
    pub slope: f64,
}

impl LawValue {
    /// Whether the value and the slope are both finite.
    pub fn is_finite(&self) -> bool {
        self.value.is_finite() && self.slope.is_finite()
    }
}

impl core::fmt::Display for LawValue {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{} `{}` (|{}| {}) at {} = {}: value {}, slope {}",
            self.kind,
            self.name,
            self.var,
            self.text,
            self.argument,
            self.at,
            self.value,
            self.slope
        )
    }
}
