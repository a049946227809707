//! `pomdp-coder prepare`: the guest SDK and the built-in domains' libraries built ahead of time.

use anyhow::Context;
use clap::Args;

use super::{runtime, Config, DataDir, ProgramBuilder};
use crate::edge::telemetry::init_tracing;

/// Build the guest SDK and the built-in domain libraries now (the first compile does it too).
#[derive(Args)]
pub struct PrepareArgs {
    #[command(flatten)]
    pub dir: DataDir,
}

/// Runs `prepare`.
pub fn run(args: PrepareArgs) -> anyhow::Result<()> {
    let PrepareArgs { dir } = args;
    init_tracing();
    let config = Config::new(dir.data);
    let programs = ProgramBuilder::new(&config.guest())?;
    let registry = config.registry();
    let rt = runtime()?;
    for name in crate::domain::list(&config.domains_dir()) {
        let domain = registry.builtin(&name)?;
        rt.block_on(programs.codec(&domain.api))
            .with_context(|| format!("domain {name}"))?;
        println!("prepared {name}");
    }
    Ok(())
}
