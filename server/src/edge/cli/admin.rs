//! `pomdp-coder admin`: users and tokens, on the server's machine against its data folder.

use anyhow::anyhow;
use clap::Args;

use super::{runtime, DataDir, Subcommand};

/// Users and tokens (run on the server's machine, against its data folder).
#[derive(Args)]
pub struct AdminArgs {
    #[command(subcommand)]
    pub command: AdminCommand,
    #[command(flatten)]
    pub dir: DataDir,
}

/// `pomdp-coder admin ...`.
#[derive(Subcommand)]
pub enum AdminCommand {
    /// Create a user and print its bearer token (shown once; only its hash is stored).
    CreateUser {
        name: String,
        /// The user may list users and revoke tokens.
        #[arg(long)]
        admin: bool,
    },
    /// Print a new token for an existing user.
    Token { name: String },
    /// Revoke every token of a user.
    Revoke { name: String },
    /// List the users.
    Users,
}

/// Runs `admin`.
pub fn run(args: AdminArgs) -> anyhow::Result<()> {
    let AdminArgs { command, dir } = args;
    let config = dir.config();
    runtime()?.block_on(async {
        let store = config.open_store().await?;
        match command {
            AdminCommand::CreateUser { name, admin } => {
                anyhow::ensure!(
                    !name.trim().is_empty() && name.len() <= 100,
                    "a user name is 1 to 100 characters"
                );
                let (user, token) = store.create_user(&name, admin).await?;
                eprintln!(
                    "created user `{}` ({}){}; its token (shown once):",
                    user.name,
                    user.id,
                    if admin { ", admin" } else { "" }
                );
                println!("{token}");
            }
            AdminCommand::Token { name } => {
                let token = store
                    .issue_token(&name)
                    .await?
                    .ok_or_else(|| anyhow!("no user `{name}`"))?;
                println!("{token}");
            }
            AdminCommand::Revoke { name } => {
                let n = store
                    .revoke_tokens(&name)
                    .await?
                    .ok_or_else(|| anyhow!("no user `{name}`"))?;
                println!("revoked {n} token(s) of `{name}`");
            }
            AdminCommand::Users => {
                for user in store.users().await? {
                    println!(
                        "{}\t{}\t{}\t{}",
                        user.name,
                        user.id,
                        if user.is_admin { "admin" } else { "user" },
                        user.created_at
                    );
                }
            }
        }
        Ok(())
    })
}
