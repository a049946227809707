//! `pomdp-coder play`: a person plays the domain's simulated world (its oracle run as the world)
//! in the terminal, and each finished episode is appended to a file in the demos format, as the
//! paper's demonstrations were recorded by hand.
//!
//! Each step draws the state (or, with `--observation-only`, only what the agent perceives)
//! with the domain's text picture and lists the actions with their keys: `1` to `9`, then `a`
//! to `z` (without `q`), in the order of `domain.toml`'s actions. `q` (or Ctrl-C, Ctrl-D, the end
//! of the input) stops without writing the episode in progress; keys that mean nothing are
//! ignored. The picture goes to stderr, the episodes to `--out` (appended) or to stdout. On a
//! terminal, keys are read one at a time (raw mode, restored on exit); on any other input, one
//! byte is one key.

use std::io::{Read, Write};
use std::path::PathBuf;

use anyhow::{anyhow, Context};
use clap::Args;

use super::{setup, DataDir, DomainArg};
use crate::domain::dataset::Step;
use crate::domain::render;
use crate::domain::world::World;
use crate::domain::Domain;

/// `pomdp-coder play`.
#[derive(Args)]
pub struct PlayArgs {
    #[command(flatten)]
    domain: DomainArg,
    /// Append each finished episode to this file (one JSON line each, the demos format);
    /// stdout when absent.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Show only what the agent perceives (the observation and the reward), not the state.
    #[arg(long)]
    observation_only: bool,
    /// Episodes to play (the paper records ten).
    #[arg(long, default_value_t = crate::domain::demos::EPISODES)]
    episodes: usize,
    /// Episode i's world is seeded with seed + i + 1 (as `demos` seeds its worlds).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    #[command(flatten)]
    dir: DataDir,
}

/// The key of action `i`: `1`..`9`, then `a`..`z` without `q`.
fn key_of(i: usize) -> Option<char> {
    let keys: Vec<char> = ('1'..='9')
        .chain(('a'..='z').filter(|&c| c != 'q'))
        .collect();
    keys.get(i).copied()
}

/// What a pressed key means.
enum Key {
    Action(usize),
    Quit,
    Nothing,
}

fn read_key(input: &mut impl Read, actions: usize) -> Key {
    let mut byte = [0u8; 1];
    match input.read(&mut byte) {
        Ok(0) | Err(_) => Key::Quit,
        // q, Ctrl-C, Ctrl-D.
        Ok(_) if matches!(byte[0], b'q' | 3 | 4) => Key::Quit,
        Ok(_) => (0..actions)
            .find(|&i| key_of(i) == Some(byte[0] as char))
            .map_or(Key::Nothing, Key::Action),
    }
}

/// Raw mode on the terminal of stdin while it lives (keys arrive one at a time, unechoed).
struct RawMode {
    saved: Option<libc::termios>,
}

impl RawMode {
    fn enable() -> RawMode {
        // SAFETY: `isatty` and `tcgetattr`/`tcsetattr` on fd 0 only read or write the termios
        // struct passed to them, which lives on this stack frame.
        unsafe {
            if libc::isatty(0) != 1 {
                return RawMode { saved: None };
            }
            let mut saved: libc::termios = std::mem::zeroed();
            if libc::tcgetattr(0, &mut saved) != 0 {
                return RawMode { saved: None };
            }
            let mut raw = saved;
            raw.c_lflag &= !(libc::ICANON | libc::ECHO | libc::ISIG);
            raw.c_cc[libc::VMIN] = 1;
            raw.c_cc[libc::VTIME] = 0;
            libc::tcsetattr(0, libc::TCSANOW, &raw);
            RawMode { saved: Some(saved) }
        }
    }
}

impl Drop for RawMode {
    fn drop(&mut self) {
        if let Some(saved) = &self.saved {
            // SAFETY: restores the settings read in `enable`.
            unsafe {
                libc::tcsetattr(0, libc::TCSANOW, saved);
            }
        }
    }
}

/// Runs `play`.
pub fn play(args: PlayArgs) -> anyhow::Result<()> {
    if args.episodes == 0 {
        return Err(anyhow!("--episodes must be at least 1"));
    }
    let s = setup(args.dir.data.clone(), &args.domain)?;
    let oracle = s.oracle()?;
    let domain = &s.domain;
    let actions = &domain.spec.actions;
    if key_of(actions.len() - 1).is_none() {
        return Err(anyhow!(
            "the domain has {} actions, more than play has keys for (34)",
            actions.len()
        ));
    }
    let menu = action_menu(actions);
    let mut out: Box<dyn Write> = match &args.out {
        Some(path) => Box::new(
            std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(path)
                .with_context(|| format!("cannot open {}", path.display()))?,
        ),
        None => Box::new(std::io::stdout()),
    };
    let mut screen = std::io::stderr();
    let _raw = RawMode::enable();
    let mut stdin = std::io::stdin().lock();
    for e in 0..args.episodes {
        let world = World::new(&oracle, crate::logic::seeds::nth(args.seed, e + 1))
            .map_err(|f| anyhow!("the oracle failed: {f}"))?;
        let game = Game {
            domain,
            menu: &menu,
            observation_only: args.observation_only,
            episode: e,
            episodes: args.episodes,
        };
        let Some(steps) = game.play(world, &mut stdin, &mut screen)? else {
            break;
        };
        writeln!(out, "{}", serde_json::to_string(&steps)?)?;
        out.flush()?;
    }
    Ok(())
}

/// Each action with its key, as the screen lists them (`[1] listen`).
fn action_menu(actions: &[serde_json::Value]) -> Vec<String> {
    actions
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let name = a.as_str().map_or_else(|| a.to_string(), str::to_string);
            format!("[{}] {name}", key_of(i).unwrap_or('?'))
        })
        .collect()
}

/// One episode's game: the domain, its action menu, and which episode of how many it is.
struct Game<'a> {
    domain: &'a Domain,
    menu: &'a [String],
    observation_only: bool,
    episode: usize,
    episodes: usize,
}

impl Game<'_> {
    /// Plays the episode in `world` with keys from `keys`, drawing each step on `screen`: its
    /// steps once it ends (done or at the step limit), none if the player quits (the episodes
    /// before it were all finished and written).
    fn play(
        &self,
        mut world: World,
        keys: &mut impl Read,
        screen: &mut impl Write,
    ) -> anyhow::Result<Option<Vec<Step>>> {
        let domain = self.domain;
        let actions = &domain.spec.actions;
        let mut steps: Vec<Step> = Vec::new();
        let mut total = 0.0;
        loop {
            let state = world
                .state_json()
                .map_err(|f| anyhow!("the oracle failed: {f}"))?;
            screen.write_all(self.screen(&state, &steps, total).as_bytes())?;
            screen.flush()?;
            let index = loop {
                match read_key(keys, actions.len()) {
                    Key::Action(i) => break i,
                    Key::Nothing => continue,
                    Key::Quit => {
                        let note = if steps.is_empty() {
                            String::new()
                        } else {
                            " (the episode in progress was not written)".to_string()
                        };
                        write!(
                            screen,
                            "\r\nquit after {} finished episode(s){note}\r\n",
                            self.episode
                        )?;
                        return Ok(None);
                    }
                }
            };
            let step = world
                .step(&actions[index])
                .map_err(|f| anyhow!("the oracle failed: {f}"))?;
            total += step.reward;
            let done = step.done;
            steps.push(step);
            if done || steps.len() >= domain.spec.max_steps {
                let last = steps.last().expect("a step was taken");
                write!(
                    screen,
                    "\r\n{} after {} steps: last observation {}, reward {}, return {total}\r\n",
                    if done { "done" } else { "step limit reached" },
                    steps.len(),
                    last.observation,
                    last.reward
                )?;
                return Ok(Some(steps));
            }
        }
    }

    /// The screen before a step: where the episode stands, the state's (or the last
    /// observation's) picture, the last step, and the action menu.
    fn screen(&self, state: &serde_json::Value, steps: &[Step], total: f64) -> String {
        let domain = self.domain;
        let mut text = format!(
            "\r\n== {}: episode {} of {}, step {} of at most {}, return so far {total}\r\n",
            domain.name(),
            self.episode + 1,
            self.episodes,
            steps.len(),
            domain.spec.max_steps
        );
        let picture = match (self.observation_only, steps.last()) {
            (false, _) => render::state(state, domain.spec.picture.as_ref()),
            (true, None) => "(nothing perceived yet)\n".to_string(),
            (true, Some(last)) => {
                render::observation(&last.observation, domain.spec.picture.as_ref())
            }
        };
        text.push_str(&picture.replace('\n', "\r\n"));
        if let Some(last) = steps.last() {
            text.push_str(&format!(
                "last: {} -> observation {}, reward {}\r\n",
                last.action, last.observation, last.reward
            ));
        }
        text.push_str(&format!("{}   [q] quit\r\n> ", self.menu.join("  ")));
        text
    }
}
