//! `synergrasp quality --input FILE.json|-`: grasp quality of contact sets.
//!
//! The input is one problem or a JSON array of problems (see
//! `synergrasp_quality::problem`); the output on stdout is one JSON object
//! `{"epsilon", "epsilon_unit", "epsilon_cone", "force_closure"}` per problem, an array for an
//! array. Bad input is reported on stderr, naming the problem and the field, with exit status 2.
use std::io::Read;
use std::process::ExitCode;

use synergrasp_quality::QualitySolver;
use synergrasp_quality::problem::parse_problems;

/// Arguments of `synergrasp quality`.
#[derive(clap::Args, Debug)]
pub struct QualityArgs {
    /// Problem file: one JSON problem or an array of them; `-` reads standard input.
    #[arg(long, short)]
    pub input: String,
}

fn fail(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("synergrasp quality: {msg}");
    ExitCode::from(2)
}

/// Runs the subcommand.
pub fn run(args: &QualityArgs) -> ExitCode {
    let mut text = String::new();
    let read = if args.input == "-" {
        std::io::stdin().read_to_string(&mut text).map(|_| ())
    } else {
        std::fs::read_to_string(&args.input).map(|t| text = t)
    };
    if let Err(e) = read {
        return fail(format!("cannot read {}: {e}", args.input));
    }
    let (problems, is_array) = match parse_problems(&text) {
        Ok(p) => p,
        Err(e) => return fail(e),
    };
    let mut solver = QualitySolver::new();
    let mut out = Vec::with_capacity(problems.len());
    for (i, p) in problems.iter().enumerate() {
        match p.evaluate(&mut solver) {
            Ok(q) => out.push(q),
            Err(e) => return fail(format!("problem {i}: {e}")),
        }
    }
    let json = if is_array { serde_json::to_string(&out) } else { serde_json::to_string(&out[0]) };
    match json {
        Ok(s) => {
            println!("{s}");
            ExitCode::SUCCESS
        }
        Err(e) => fail(e),
    }
}
