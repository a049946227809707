//! `pomdp-coder sample`: a program's outcome distribution for one condition.

use anyhow::anyhow;
use clap::Args;

use super::{
    dataset, print_json, read_program, setup, DataDir, DistributionAnswer, Effort, Outcome,
    ProgramArgs,
};

/// Print a program's outcome distribution for one condition.
#[derive(Args)]
pub struct SampleArgs {
    #[command(flatten)]
    pub target: ProgramArgs,
    /// The condition as JSON: `{}` (initial), `{"state","action"}` (transition),
    /// `{"next_state","action"}` (observation), `{"state","action","next_state"}` (reward).
    #[arg(long)]
    pub condition: String,
    /// Samples to draw when the program cannot be enumerated.
    #[arg(short = 'n', long)]
    pub samples: Option<u32>,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// Runs `sample`.
pub fn run(args: SampleArgs) -> anyhow::Result<()> {
    let SampleArgs {
        target: ProgramArgs {
            domain,
            kind,
            program,
        },
        condition,
        samples,
        seed,
        json,
        dir,
    } = args;
    let data_dir = dir.data;
    let condition: serde_json::Value =
        serde_json::from_str(&condition).map_err(|e| anyhow!("the condition is not JSON: {e}"))?;
    let s = setup(data_dir, &domain)?;
    let (source, _) = read_program(&s.domain, &program, &[kind])?;
    let codec = s.rt.block_on(s.programs.codec(&s.domain.api))?;
    let mut codec = codec.instantiate(seed).map_err(|e| anyhow!("{e}"))?;
    let wire = dataset::condition_wire(&mut codec, kind, &condition).map_err(|e| anyhow!("{e}"))?;
    let built =
        s.rt.block_on(s.programs.build(&s.domain.api, &source, &[kind]))?;
    let effort = Effort {
        paths: s.config.limits.enumeration_paths,
        samples: samples.unwrap_or(s.domain.samples_for(kind) as u32),
        seed,
    };
    let answer = match &built.program {
        Err(failure) => DistributionAnswer::failed(failure.outcome(), failure.diagnostics()),
        Ok(program) => DistributionAnswer::of_program(program, kind, &wire, &mut codec, effort),
    };
    if json {
        print_json(&serde_json::to_value(&answer)?);
    } else if answer.outcome != Outcome::Ok {
        println!("outcome: {}\n{}", answer.outcome, answer.diagnostics);
    } else {
        println!(
            "{} ({})",
            if answer.exact { "exact" } else { "sampled" },
            serde_json::to_value(answer.method)?
        );
        for o in &answer.outcomes {
            match (o.probability, o.count) {
                (Some(p), _) => println!("  {p:.6}  {}", o.outcome),
                (None, count) => println!("  {:>8}  {}", count.unwrap_or(0), o.outcome),
            }
        }
    }
    Ok(())
}
