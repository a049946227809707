//! `pomdp-coder render`: a text picture of a state.

use anyhow::anyhow;
use clap::Args;

use super::{dataset, setup, DataDir, DomainArg};

/// Print a text picture of a state (JSON).
#[derive(Args)]
pub struct RenderArgs {
    #[command(flatten)]
    pub domain: DomainArg,
    /// The state as JSON, in the domain's form.
    #[arg(long)]
    pub state: String,
    #[command(flatten)]
    pub dir: DataDir,
}

/// Runs `render`.
pub fn run(args: RenderArgs) -> anyhow::Result<()> {
    let RenderArgs { domain, state, dir } = args;
    let data_dir = dir.data;
    let state: serde_json::Value =
        serde_json::from_str(&state).map_err(|e| anyhow!("the state is not JSON: {e}"))?;
    let s = setup(data_dir, &domain)?;
    let codec = s.rt.block_on(s.programs.codec(&s.domain.api))?;
    let mut codec = codec.instantiate(0).map_err(|e| anyhow!("{e}"))?;
    dataset::to_wire(&mut codec, guest_sdk::abi::TYPE_STATE, &state)
        .map_err(|e| anyhow!("the state does not fit {}'s State: {e}", s.domain.name()))?;
    print!(
        "{}",
        crate::domain::render::state(&state, s.domain.spec.picture.as_ref())
    );
    Ok(())
}
