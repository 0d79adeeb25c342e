//! `trajtui ptp`: one time-optimal 1-D point-to-point profile; a refusal of the planner is
//! printed as `error: ...` with exit code 1.

use std::io::Write;

use serde::Serialize;
use trajgen::ptp::{PtpLimits, PtpProblem, time_optimal};

use crate::cli::PtpArgs;
use crate::error::{Failure, written};

/// The JSON object `trajtui ptp --json` prints.
#[derive(Debug, Serialize)]
struct PtpOutput {
    duration: f64,
    tau: [f64; 7],
    case: u8,
}

/// Run `trajtui ptp`, writing to `out`.
pub fn run(args: &PtpArgs, out: &mut impl Write) -> Result<(), Failure> {
    let problem = PtpProblem::new(
        args.distance,
        args.v0,
        args.ve,
        PtpLimits::new(args.vmax, args.amax, args.jmax),
    );
    // A refusal of the planner (an invalid or unsupported value, a distance too short, a
    // profile f64 cannot hold) is not a malformed command line: exit code 1, as for a
    // trajectory `check` rejects. Exit code 2 stays with clap's parse errors.
    let profile = time_optimal(&problem).map_err(|e| Failure::File(e.to_string()))?;
    let output = PtpOutput {
        duration: profile.duration(),
        tau: profile.tau(),
        case: profile.case(),
    };
    let text = if args.json {
        serde_json::to_string(&output).map_err(|e| Failure::File(e.to_string()))?
    } else {
        let tau: Vec<String> = output.tau.iter().map(|t| format!("{t:.6}")).collect();
        format!(
            "duration {:.6} s, case {}, tau [{}]",
            output.duration,
            output.case,
            tau.join(", ")
        )
    };
    written(writeln!(out, "{text}"))
}
