//! Maximum-likelihood estimates for training the HMMs from labelled demonstrations (SPEC
//! section 7): exponential rates, truncated-exponential rates, and the self-transition
//! probability; and the Baum-Welch refinement of a shape model from the same demonstrations
//! without their labels.
//!
//! NaN samples are missing values (as in [`crate::intent::hmm`]) and are skipped.
//!
//! # Files
//! - `error.rs`: [`TrainError`];
//! - `rates.rs`: the exponential and truncated-exponential rates, and the truncated
//!   exponential's mean and variance;
//! - `transition.rs`: the self-transition probability ([`self_transition_mle`]) and
//!   [`sticky_transmat`];
//! - `demonstration.rs`: [`Demonstration`];
//! - `labels.rs`: [`train_shape_model`], a shape class's HMM from labelled demonstrations, and
//!   [`SelfTransition`];
//! - `own_grasp.rs`: [`own_grasp_approach`] and [`is_own_grasp_approach`];
//! - `refine.rs`: [`refine_shape_model`], the Baum-Welch refinement, with [`ShapeFit`] and the
//!   checks that the states stay the grasps.

mod demonstration;
mod error;
mod labels;
mod own_grasp;
mod rates;
mod refine;
mod transition;

pub use demonstration::Demonstration;
pub use error::TrainError;
pub use labels::{train_shape_model, SelfTransition};
pub use own_grasp::{is_own_grasp_approach, own_grasp_approach};
pub use rates::{
    exponential_rate_mle, truncated_exponential_mean, truncated_exponential_rate_for_mean,
    truncated_exponential_rate_mle, truncated_exponential_variance,
};
pub use refine::{
    decoded_as_own, keeps_grasps, nearest_states, refine_shape_model, RefineReport, RefineStop,
    ShapeFit,
};
pub use transition::{self_transition_mle, sticky_transmat, SelfTransitionFit};
