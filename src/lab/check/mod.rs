//! Checking pictures against a reference, pixel by pixel, by which face is visible.
//!
//! Two face-id images are compared ([`Comparison`]). Along polygon edges two rasterisers
//! may disagree by their coverage rules (tiny-skia's scan converter against the
//! z-buffer's top-left rule), so the decisive figure is the **interior mismatch**: among
//! *interior* pixels, those whose 3x3 neighbourhood holds a single face (or only
//! background) in both images and that show a face in at least one, the fraction whose
//! faces differ. A wrong drawing order shows up there; coverage rules cannot.
//!
//! Every check goes one way: the [`Reference`]'s pictures of a set of views are drawn
//! once ([`Truth`]), then [`evaluate`] draws a method's face-id image of each view and
//! compares ([`Evaluation`], per view and worst). The views themselves come from
//! [`check_views`]; [`audit`] runs a whole scene through every invariant for the fuzzer.
//! Anti-aliased pictures are judged apart, by colour on edge pixels against a supersampled
//! z-buffer ([`aa_error`]).

mod aa;
mod audit;
mod comparison;
mod evaluate;
mod reference;
mod views;

pub use aa::{AaError, aa_error};
pub use audit::{AuditFailure, Audited, audit};
pub use comparison::{COLOUR_TOLERANCE, Comparison};
pub use evaluate::{Evaluation, Timing, ViewCheck, evaluate};
pub use reference::{Reference, Truth, TruthPicture, TruthView, coplanar_rule};
pub use views::{CheckView, ViewKind, check_views};
