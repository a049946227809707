-- 0002: learning runs (the paper's LearnModel per model kind), their candidate trees, every LLM
-- exchange, and the model sets they produce. Never edit once landed; add a new numbered file.
--
-- Resumption rests on two keys: a node is (run_id, kind, sequence) and an exchange is
-- (run_id, kind, sequence, attempt). A restarted run rebuilds each tree from its nodes and
-- serves the in-flight node's already answered exchanges from this table instead of asking
-- again; a node and its parent's Beta update are written in one transaction.

-- A learning run: which dataset, which kinds, which proposer, its settings and its state.
-- A run may continue an earlier one (online learning: more episodes, the same trees); its
-- settings name that run, and its trees start from the earlier nodes, re-scored.
CREATE TABLE learning_runs (
    id          TEXT PRIMARY KEY,               -- uuid
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    dataset_id  TEXT NOT NULL REFERENCES datasets(id) ON DELETE CASCADE,
    episodes    INTEGER NOT NULL,               -- the dataset's first N episodes are this run's data
    domain      TEXT NOT NULL,
    kinds       TEXT NOT NULL,                  -- JSON array of kind names
    proposer    TEXT NOT NULL,                  -- 'openai', 'scripted', 'replay', 'tabular'
    proposer_label TEXT NOT NULL,               -- as shown, e.g. 'hand-written (scripted)'
    settings    TEXT NOT NULL,                  -- JSON: budget, smoothing, seed, script or replayed run
    state       TEXT NOT NULL DEFAULT 'queued', -- queued, running, succeeded, failed, cancelled
    error       TEXT,                           -- why it failed or stopped, for people
    model_set_id TEXT,                          -- set when it succeeded
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    updated_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX learning_runs_user ON learning_runs(user_id);
CREATE INDEX learning_runs_state ON learning_runs(state);

-- One model kind of a run: its own loop's state and its best node when finished.
CREATE TABLE learning_kinds (
    run_id      TEXT NOT NULL REFERENCES learning_runs(id) ON DELETE CASCADE,
    kind        TEXT NOT NULL,                  -- initial, transition, observation, reward
    state       TEXT NOT NULL DEFAULT 'queued', -- queued, running, succeeded, failed, cancelled
    best_sequence INTEGER,                      -- the returned node, when finished
    error       TEXT,
    PRIMARY KEY (run_id, kind)
);

-- A candidate program: a node of a kind's tree.
CREATE TABLE learning_nodes (
    run_id      TEXT NOT NULL REFERENCES learning_runs(id) ON DELETE CASCADE,
    kind        TEXT NOT NULL,
    sequence    INTEGER NOT NULL,               -- insertion order within (run, kind), from 0
    parent      INTEGER,                        -- the refined node's sequence; NULL for a root
    source      TEXT,                           -- the program (NULL when no reply had code)
    explanation TEXT NOT NULL DEFAULT '',       -- the LLM's prose around the code
    outcome     TEXT NOT NULL,                  -- ok, or the last failure: compile_error, trapped, no_code, ...
    diagnostics TEXT NOT NULL DEFAULT '',       -- the last failure's message
    coverage    REAL,                           -- both halves; NULL when it never ran
    train_coverage REAL,
    test_coverage REAL,
    test_log_likelihood REAL,                   -- of the covered test samples, when exact
    exact       INTEGER NOT NULL DEFAULT 0,     -- every condition enumerated exactly
    alpha       REAL NOT NULL,                  -- Beta(alpha, beta), updated as children arrive
    beta        REAL NOT NULL,
    counterexamples TEXT NOT NULL DEFAULT '[]', -- JSON: the training conditions it fails, for its refinement prompt
    attempts    INTEGER NOT NULL,               -- exchanges it took (re-asks and bug fixes included)
    carried     INTEGER NOT NULL DEFAULT 0,     -- copied from the run this one continues, re-scored on its data
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    PRIMARY KEY (run_id, kind, sequence)
);

-- One prompt and its answer (or its failure), written before the answer is used.
CREATE TABLE learning_exchanges (
    run_id      TEXT NOT NULL REFERENCES learning_runs(id) ON DELETE CASCADE,
    kind        TEXT NOT NULL,
    sequence    INTEGER NOT NULL,               -- the node it builds
    attempt     INTEGER NOT NULL,               -- 0 for the first ask of that node
    purpose     TEXT NOT NULL,                  -- initial, refine, fix, reask
    prompt      TEXT NOT NULL,                  -- JSON array of chat messages {role, content}
    response    TEXT,                           -- NULL when it failed
    error       TEXT,                           -- the failure (timeout, HTTP status), without secrets
    proposer    TEXT NOT NULL,                  -- label of who answered
    model       TEXT NOT NULL DEFAULT '',
    prompt_tokens INTEGER,
    completion_tokens INTEGER,
    latency_ms  INTEGER NOT NULL DEFAULT 0,
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    PRIMARY KEY (run_id, kind, sequence, attempt)
);

-- One program per kind, ready for planning sessions: the result of a successful run, or
-- assembled through the API from submitted programs (then run_id is NULL). A kind it lacks is
-- taken from the domain's oracle when a session uses the set.
CREATE TABLE model_sets (
    id          TEXT PRIMARY KEY,               -- uuid
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    run_id      TEXT UNIQUE REFERENCES learning_runs(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    programs    TEXT NOT NULL,                  -- JSON object: kind -> {sequence, source, coverage, train_coverage, test_coverage}
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX model_sets_user ON model_sets(user_id);
