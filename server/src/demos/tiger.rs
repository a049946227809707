//! Tiger's demonstrator: listen one to three times, then open the treasure door.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

use super::ExpertMemory;

pub fn expert(state: &Value, memory: &mut ExpertMemory, rng: &mut ChaCha8Rng) -> Option<Value> {
    if memory.steps == 0 {
        memory.plan = rng.random_range(1..=3);
    }
    if memory.steps < memory.plan {
        return Some(Value::from("LISTEN"));
    }
    let tiger_left = state["tiger_location"] == 0;
    Some(Value::from(if tiger_left {
        "OPEN_RIGHT"
    } else {
        "OPEN_LEFT"
    }))
}
