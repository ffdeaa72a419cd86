//! The paper's two protocols and the recorder: the survey ("Data collecting") and the test
//! ("In-field test") drive the robot and plan every scan and photo; the recorder reads the
//! radio, the camera and the people at those instants and writes the dataset.

mod check;
mod error;
mod inputs;
mod plan;
mod recorder;
mod sensors;
mod session;
mod survey_protocol;
mod test_protocol;
mod visibility;

pub use check::{check_scenario, explain_run_error, RunCheck, ScenarioCheck};
pub use error::RunError;
pub use inputs::{check_recording, same_recording, same_scene, SCENARIO_COPY, SCENE_COPY};
pub use plan::{RecordPlan, RunPlan};
pub use recorder::{record_survey, record_test, Progress, RunSummary};
pub use sensors::{render_shots, DaySensors, Shot};
pub use session::{standing_session, Session, Stance};
pub use survey_protocol::plan_survey;
pub use test_protocol::{nearest_cell, plan_test};
pub use visibility::Visibility;
