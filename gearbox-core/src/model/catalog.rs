//! A catalog of gear trains: the names a command line dispatches on, each turned into a
//! call with the concrete variant type (see [`VariantVisitor`]).
//!
//! The built-in trains are one catalog (`gearbox::models::Builtin`); a user's crate declares
//! its own with [`catalog!`](crate::catalog!) and hands it to `gearbox::cli::main`, which
//! gives that crate's binary every `gearbox` command for its trains.

use crate::model::{TrainInfo, VariantVisitor};

/// A set of trains that can be looked up by name.
pub trait Catalog {
    /// The trains, in listing order.
    fn trains(&self) -> &[TrainInfo];

    /// Call `visitor` with the variant `variant` of the train `train`; `None` when the
    /// catalog has no such train or the train no such variant.
    fn visit_variant<V: VariantVisitor>(
        &self,
        train: &str,
        variant: &str,
        visitor: V,
    ) -> Option<V::Output>;

    /// The train of this name.
    fn train(&self, name: &str) -> Result<&TrainInfo, LookupError> {
        self.trains()
            .iter()
            .find(|t| t.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.trains().iter().map(|t| t.name).collect();
                LookupError::Model {
                    name: name.to_string(),
                    hint: hint(name, &names),
                    known: names.join(", "),
                }
            })
    }

    /// Call `visitor` with the named variant of the named train (the train's first variant
    /// when `variant` is `None`).
    fn visit<V: VariantVisitor>(
        &self,
        train: &str,
        variant: Option<&str>,
        visitor: V,
    ) -> Result<V::Output, LookupError> {
        let info = self.train(train)?;
        let v = variant.unwrap_or(info.variants[0].name);
        let names: Vec<&str> = info.variants.iter().map(|v| v.name).collect();
        if !names.contains(&v) {
            return Err(LookupError::Variant {
                model: train.to_string(),
                name: v.to_string(),
                hint: hint(v, &names),
                known: names.join(", "),
            });
        }
        self.visit_variant(train, v, visitor)
            .ok_or_else(|| LookupError::Variant {
                model: train.to_string(),
                name: v.to_string(),
                hint: String::new(),
                known: names.join(", "),
            })
    }
}

/// Why a train or variant name was not found.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum LookupError {
    /// No train of that name.
    #[error("unknown model `{name}`{hint} (models: {known})")]
    Model {
        /// The name asked for.
        name: String,
        /// `; did you mean `x`?` when a known name is close, else empty.
        hint: String,
        /// Known models.
        known: String,
    },
    /// The train has no variant of that name.
    #[error("model `{model}` has no variant `{name}`{hint} (variants: {known})")]
    Variant {
        /// The model.
        model: String,
        /// The name asked for.
        name: String,
        /// `; did you mean `x`?` when a known name is close, else empty.
        hint: String,
        /// Known variants.
        known: String,
    },
}

/// The candidate closest to `name` by edit distance (insertions, deletions, substitutions
/// and transpositions of adjacent characters), if it is close enough to be a typing slip:
/// at most a quarter of the longer name's length (one edit for short names), and fewer
/// edits than the name has characters (so that `x` does not "mean" `y`). Of equally close
/// candidates the first sharing the name's first character wins, else the first.
pub fn closest<'a>(name: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let name_len = name.chars().count();
    let first = name.chars().next();
    candidates
        .iter()
        .map(|c| (edit_distance(name, c), *c))
        .filter(|(d, c)| {
            let longest = name_len.max(c.chars().count());
            *d > 0 && *d <= (longest / 4).max(1) && *d < name_len.max(1)
        })
        .min_by_key(|(d, c)| (*d, c.chars().next() != first))
        .map(|(_, c)| c)
}

/// `; did you mean `x`?` for the closest candidate, or the empty string.
pub fn hint(name: &str, candidates: &[&str]) -> String {
    closest(name, candidates)
        .map(|c| format!("; did you mean `{c}`?"))
        .unwrap_or_default()
}

/// The optimal-string-alignment distance (Damerau–Levenshtein without repeated edits of
/// one substring) between two strings, by characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let w = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * w];
    for i in 0..=a.len() {
        d[i * w] = i;
    }
    for (j, v) in d.iter_mut().enumerate().take(w) {
        *v = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[(i - 1) * w + j] + 1)
                .min(d[i * w + j - 1] + 1)
                .min(d[(i - 1) * w + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[(i - 2) * w + j - 2] + 1);
            }
            d[i * w + j] = v;
        }
    }
    d[a.len() * w + b.len()]
}

/// Declare a catalog of trains declared with `gear_train!`, by the paths of their modules:
///
/// ```
/// use gearbox_core::{Catalog, catalog, gear_train};
///
/// gear_train! {
///     /// One inertia on a spring to ground.
///     pub train spring {
///         param j = 0.2;
///         param k = 500.0;
///         input t;
///         body rotor { inertia: j }
///         shaft s: rotor -> ground { stiffness: k }
///         torque t -> rotor;
///         output angle = angle(rotor);
///     }
/// }
///
/// catalog! {
///     /// The trains of this crate.
///     pub struct MyTrains { spring }
/// }
///
/// assert_eq!(MyTrains.trains()[0].name, "spring");
/// assert!(MyTrains.train("sprung").unwrap_err().to_string().contains("did you mean `spring`"));
/// ```
///
/// A module path may be qualified (`gearbox::models::tiltrotor`), so a catalog can hold
/// built-in trains beside a crate's own.
#[macro_export]
macro_rules! catalog {
    ($(#[$meta:meta])* $vis:vis struct $name:ident { $($($seg:ident)::+),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, Default)]
        $vis struct $name;

        impl $name {
            /// The trains of the catalog, in listing order.
            pub const TRAINS: &'static [$crate::TrainInfo] = &[$($($seg)::+::INFO),*];
        }

        impl $crate::Catalog for $name {
            fn trains(&self) -> &[$crate::TrainInfo] {
                Self::TRAINS
            }

            fn visit_variant<V: $crate::VariantVisitor>(
                &self,
                train: &str,
                variant: &str,
                visitor: V,
            ) -> ::core::option::Option<V::Output> {
                $(
                    if train == $($seg)::+::INFO.name {
                        return $($seg)::+::visit(variant, visitor);
                    }
                )*
                let _ = (variant, visitor);
                ::core::option::Option::None
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_counts_insertions_deletions_substitutions_and_swaps() {
        assert_eq!(edit_distance("simulate", "simulate"), 0);
        assert_eq!(edit_distance("simulat", "simulate"), 1);
        assert_eq!(edit_distance("simulatee", "simulate"), 1);
        assert_eq!(edit_distance("simulbte", "simulate"), 1);
        assert_eq!(edit_distance("tiltortor", "tiltrotor"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }

    #[test]
    fn closest_suggests_slips_only() {
        let names = ["tiltrotor", "oscillator", "shaft10", "shaft50", "k1", "b1"];
        assert_eq!(closest("tiltrotr", &names), Some("tiltrotor"));
        assert_eq!(closest("osilator", &names), Some("oscillator"));
        assert_eq!(closest("shaft5", &names), Some("shaft50"));
        assert_eq!(closest("k2", &names), Some("k1"));
        assert_eq!(closest("x", &names), None);
        assert_eq!(closest("planetary", &names), None);
        assert_eq!(
            closest("tiltrotor", &names),
            None,
            "an exact name is no slip"
        );
    }
}
