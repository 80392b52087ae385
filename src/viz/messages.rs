//! The JSON messages of the recognisers' answers (`/recognizers/*`), the trial's state
//! (`/trial`) and, live, how the trial ended (`/trial_result`), each with its JSON schema.

use foxglove::{Encode, Schema};
use serde::Serialize;

/// Implements [`Encode`] as JSON with a JSON schema of the given name.
macro_rules! json_encode {
    ($t:ty, $name:expr, $schema:expr) => {
        impl Encode for $t {
            type Error = serde_json::Error;
            fn get_schema() -> Option<Schema> {
                Some(Schema::new($name, "jsonschema", $schema.as_bytes()))
            }
            fn get_message_encoding() -> String {
                "json".into()
            }
            fn encode(&self, buf: &mut impl foxglove::bytes::BufMut) -> Result<(), Self::Error> {
                let bytes = serde_json::to_vec(self)?;
                buf.put_slice(&bytes);
                Ok(())
            }
        }
    };
}

/// A recogniser's answer on a tick (`/recognizers/*`).
#[derive(Serialize)]
pub(super) struct RecognizerMessage {
    pub(super) t_s: f64,
    pub(super) target: String,
    pub(super) probability: f64,
    pub(super) confident: bool,
    pub(super) posterior: Vec<f64>,
    pub(super) labels: Vec<String>,
}

const RECOGNIZER_SCHEMA: &str = r#"{"type":"object","properties":{"t_s":{"type":"number"},"target":{"type":"string"},"probability":{"type":"number"},"confident":{"type":"boolean"},"posterior":{"type":"array","items":{"type":"number"}},"labels":{"type":"array","items":{"type":"string"}}}}"#;

/// The trial's state on a tick (`/trial`).
#[derive(Serialize)]
pub(super) struct TrialMessage {
    pub(super) t_s: f64,
    pub(super) heading_for: String,
    pub(super) position_error_m: f64,
    pub(super) orientation_error_deg: f64,
    pub(super) assist_target: String,
    pub(super) contact: bool,
}

const TRIAL_SCHEMA: &str = r#"{"type":"object","properties":{"t_s":{"type":"number"},"heading_for":{"type":"string"},"position_error_m":{"type":"number"},"orientation_error_deg":{"type":"number"},"assist_target":{"type":"string"},"contact":{"type":"boolean"}}}"#;

json_encode!(
    RecognizerMessage,
    "intent_teleop.RecognizerAnswer",
    RECOGNIZER_SCHEMA
);
json_encode!(TrialMessage, "intent_teleop.TrialState", TRIAL_SCHEMA);

/// How a trial ended (`/trial_result`, live only; a file has it as metadata).
#[cfg(feature = "live")]
#[derive(Serialize)]
pub(crate) struct ResultMessage {
    pub t_s: f64,
    pub success: bool,
    pub completion_time_s: f64,
    pub target: String,
    pub mode: String,
}

#[cfg(feature = "live")]
const RESULT_SCHEMA: &str = r#"{"type":"object","properties":{"t_s":{"type":"number"},"success":{"type":"boolean"},"completion_time_s":{"type":"number"},"target":{"type":"string"},"mode":{"type":"string"}}}"#;

#[cfg(feature = "live")]
json_encode!(ResultMessage, "intent_teleop.TrialResult", RESULT_SCHEMA);
