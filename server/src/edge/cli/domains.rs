//! `pomdp-coder domains`: the domains with their kinds, actions and hyperparameters.

use clap::Args;

use super::*;

/// List the domains (built in, and those the local user registered) with their model
/// kinds, actions and hyperparameters.
#[derive(Args)]
pub struct DomainsArgs {
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

/// Runs `domains`.
pub fn run(args: DomainsArgs) -> anyhow::Result<()> {
    let DomainsArgs { json, dir } = args;
    let data_dir = dir.data;
    let config = Config::new(data_dir);
    let rt = runtime()?;
    let registry = config.registry();
    let user = local_user_id(&config, &rt)?.unwrap_or_default();
    let (builtin, own) = registry.names(&user);
    let mut listed = Vec::new();
    for name in builtin.iter().chain(&own) {
        let domain = registry.find(&user, name)?;
        listed.push(serde_json::to_value(&domain.spec)?);
    }
    if json {
        print_json(&serde_json::json!({ "domains": listed }));
        return Ok(());
    }
    for spec in &listed {
        let names = |key: &str| -> String {
            spec[key]
                .as_array()
                .into_iter()
                .flatten()
                .map(|v| {
                    v.as_str()
                        .map(str::to_string)
                        .unwrap_or_else(|| v.to_string())
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        println!("{}", spec["name"].as_str().unwrap_or("?"));
        println!("  kinds:   {}", names("kinds"));
        println!("  actions: {}", names("actions"));
        println!(
            "  discount {}, max steps {}, planner {}",
            spec["discount"], spec["max_steps"], spec["planner"]
        );
    }
    Ok(())
}
