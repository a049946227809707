//! `pomdp-coder domains`: the domains with their kinds, actions and hyperparameters;
//! `domains register FOLDER` and `domains delete NAME`, the local user's own domains, by the
//! same use case as `POST /v1/domains` and `DELETE /v1/domains/{name}` (`app::domains`).

use clap::{Args, Subcommand};

use super::{
    local_user_id, print_json, read_file, runtime, Arc, Config, DataDir, PathBuf, ProgramBuilder,
};
use crate::app::domains::{Registration, SharedDomains};
use crate::app::jobs::Caps;

/// List the domains (built in, and those the local user registered) with their model
/// kinds, actions and hyperparameters; or register or delete one of the local user's.
#[derive(Args)]
pub struct DomainsArgs {
    #[command(subcommand)]
    pub action: Option<DomainsAction>,
    #[arg(long, global = true)]
    pub json: bool,
    #[command(flatten)]
    pub dir: DataDir,
}

#[derive(Subcommand)]
pub enum DomainsAction {
    /// Register a domain folder (`domain.toml`, `api.rs`, optional `oracle.rs` and `expert.rs`)
    /// as the local user's, with the checks and the build a registration over HTTP has.
    Register { folder: PathBuf },
    /// Delete one of the local user's domains; refused while stored work refers to it unless
    /// `--cascade`, which deletes that work too.
    Delete {
        name: String,
        #[arg(long)]
        cascade: bool,
    },
}

/// Runs `domains`.
pub fn run(args: DomainsArgs) -> anyhow::Result<()> {
    let DomainsArgs { action, json, dir } = args;
    match action {
        None => list(dir, json),
        Some(action) => change(dir.config(), action, json),
    }
}

/// Registers or deletes one of the local user's domains.
fn change(config: Config, action: DomainsAction, json: bool) -> anyhow::Result<()> {
    let rt = runtime()?;
    std::fs::create_dir_all(&config.data_dir)?;
    let programs = Arc::new(ProgramBuilder::new(&config.guest())?);
    let registry = Arc::new(config.registry());
    rt.block_on(async move {
        let store = config.open_store().await?;
        let user = store.ensure_user(crate::store::users::LOCAL_USER).await?;
        let domains = SharedDomains::new(store, registry, programs);
        domains.repair().await?;
        match action {
            DomainsAction::Register { folder } => {
                let file = |name: &str| folder.join(name);
                let optional = |name: &str| -> anyhow::Result<Option<String>> {
                    match file(name).exists() {
                        true => Ok(Some(read_file(&file(name), name)?)),
                        false => Ok(None),
                    }
                };
                let registration = Registration {
                    domain_toml: read_file(&file("domain.toml"), "domain.toml")?,
                    api: read_file(&file("api.rs"), "api.rs")?,
                    oracle: optional("oracle.rs")?,
                    expert: optional("expert.rs")?,
                };
                let cap = Some(Caps::default().domains);
                let registered = crate::guest::fair::as_user(
                    user.id.clone(),
                    domains.register(&user.id, registration, cap, None),
                )
                .await?;
                for change in &registered.oracle_reading {
                    eprintln!("oracle.rs: read as a reply is: {change}");
                }
                let name = &registered.domain.spec.name;
                match json {
                    true => print_json(&serde_json::json!({ "registered": name })),
                    false => println!("registered `{name}`"),
                }
            }
            DomainsAction::Delete { name, cascade } => {
                let dependents = domains.delete(&user.id, &name, cascade).await?;
                match json {
                    true => print_json(&serde_json::json!({
                        "deleted": name,
                        "dependents": dependents,
                    })),
                    false => match dependents.describe() {
                        with if with.is_empty() => println!("deleted `{name}`"),
                        with => println!("deleted `{name}` with {with}"),
                    },
                }
            }
        }
        Ok(())
    })
}

/// Prints the domains the local user sees.
fn list(dir: DataDir, json: bool) -> anyhow::Result<()> {
    let config = dir.config();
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
