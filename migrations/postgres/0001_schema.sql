-- PostgreSQL 15 schema equal to the SQLite migrations 0001–0009 (migrations/*.sql), with every
-- ALTER folded in: the same tables, the same column names and the same meaning, so that the same
-- sqlx queries ($1 placeholders) run on both backends. Never edit once landed: a later schema
-- change adds the next numbered file in both folders (migrations/ and migrations/postgres/),
-- each in its own dialect.
--
-- Types: SQLite INTEGER -> BIGINT (decoded as i64), except the columns the Rust side reads as
-- `bool` -> BOOLEAN; REAL -> DOUBLE PRECISION; BLOB -> BYTEA; TEXT -> TEXT. JSON columns stay
-- TEXT (read and written as strings). Timestamps stay TEXT in the same spelling as SQLite's
-- strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), e.g. 2026-12-20T07:30:00.123Z.

-- ---------------------------------------------------------------------------------------------
-- 0001: users and their bearer tokens, datasets of episodes, planning sessions and their steps.

-- A person (or script) using the service. Every stored resource belongs to one.
CREATE TABLE users (
    id          TEXT PRIMARY KEY,               -- uuid
    name        TEXT NOT NULL UNIQUE,
    is_admin    BOOLEAN NOT NULL DEFAULT FALSE,
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'))
);

-- Bearer tokens: only the SHA-256 of the token is stored; the token is printed once.
CREATE TABLE tokens (
    hash        TEXT PRIMARY KEY,               -- hex SHA-256 of the token
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    revoked_at  TEXT
);
CREATE INDEX tokens_user ON tokens(user_id);

-- A dataset of episodes for one domain.
CREATE TABLE datasets (
    id          TEXT PRIMARY KEY,               -- uuid
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    name        TEXT NOT NULL,
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    -- (0009) An observation-only dataset's episodes are steps {action, observation, reward,
    -- done} without `state` and `next_state` (a real robot rarely has its true states); they
    -- are scored by their evidence, not by coverage, and learned from jointly.
    observation_only BOOLEAN NOT NULL DEFAULT FALSE
);
CREATE INDEX datasets_user ON datasets(user_id);

-- One episode of a dataset: its steps as the JSON list the demos format uses.
CREATE TABLE episodes (
    dataset_id  TEXT NOT NULL REFERENCES datasets(id) ON DELETE CASCADE,
    position    BIGINT NOT NULL,                -- 0-based order within the dataset
    steps       TEXT NOT NULL,                  -- JSON array of {state, action, observation, reward, done, next_state}
    source      TEXT NOT NULL DEFAULT 'upload', -- 'upload', 'demos', or 'session:<id>'
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    PRIMARY KEY (dataset_id, position)
);

-- A planning session: a model set, a belief, a planner, optionally a simulated world.
-- Everything random in step k derives from (seed, k), so the row plus its steps is the whole
-- session: a restart rebuilds it exactly.
CREATE TABLE sessions (
    id          TEXT PRIMARY KEY,               -- uuid
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    models      TEXT NOT NULL,                  -- 'oracle' or a model set id
    settings    TEXT NOT NULL,                  -- JSON: planner, particles, budgets
    seed        BIGINT NOT NULL,
    world_seed  BIGINT,                         -- NULL: no simulated world
    world_state BYTEA,                          -- the world's true state (canonical bytes)
    belief      BYTEA NOT NULL,                 -- postcard of [(state bytes, weight)]
    steps       BIGINT NOT NULL DEFAULT 0,
    done        BOOLEAN NOT NULL DEFAULT FALSE,
    rejuvenations_left BIGINT NOT NULL,
    closed_at   TEXT,
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    updated_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'))
);
CREATE INDEX sessions_user ON sessions(user_id);

-- (0007) The sessions of a user that are not closed, indexed by themselves (issue 21): the
-- per-user session cap counts them where a session is inserted, inside the inserting
-- transaction; closed sessions stay as rows, so without this index the count would read every
-- session the user ever had while holding the write lock.
CREATE INDEX sessions_user_not_closed ON sessions(user_id) WHERE closed_at IS NULL;

-- One step of a session, appended in the same transaction that updates the session's belief.
CREATE TABLE session_steps (
    session_id  TEXT NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
    position    BIGINT NOT NULL,
    record      TEXT NOT NULL,                  -- JSON: action, observation, reward, done, filter report
    -- (0006) The belief after the step, so the history can be read back as it was (the
    -- console's timeline shows the belief at the step it is scrubbed to). NULL for steps stored
    -- before 0006: not recoverable without replaying the filter.
    belief      BYTEA,                          -- postcard of [(state bytes, weight)], as sessions.belief
    PRIMARY KEY (session_id, position)
);

-- ---------------------------------------------------------------------------------------------
-- 0002: learning runs (the paper's LearnModel per model kind), their candidate trees, every LLM
-- exchange, and the model sets they produce.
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
    episodes    BIGINT NOT NULL,                -- the dataset's first N episodes are this run's data
    domain      TEXT NOT NULL,
    kinds       TEXT NOT NULL,                  -- JSON array of kind names
    proposer    TEXT NOT NULL,                  -- 'openai', 'scripted', 'replay', 'tabular'
    proposer_label TEXT NOT NULL,               -- as shown, e.g. 'hand-written (scripted)'
    settings    TEXT NOT NULL,                  -- JSON: budget, smoothing, seed, script or replayed run
    state       TEXT NOT NULL DEFAULT 'queued', -- queued, running, succeeded, failed, cancelled
    error       TEXT,                           -- why it failed or stopped, for people
    model_set_id TEXT,                          -- set when it succeeded
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    updated_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'))
);
CREATE INDEX learning_runs_user ON learning_runs(user_id);
CREATE INDEX learning_runs_state ON learning_runs(state);

-- One model kind of a run: its own loop's state and its best node when finished.
CREATE TABLE learning_kinds (
    run_id      TEXT NOT NULL REFERENCES learning_runs(id) ON DELETE CASCADE,
    kind        TEXT NOT NULL,                  -- initial, transition, observation, reward
    state       TEXT NOT NULL DEFAULT 'queued', -- queued, running, succeeded, failed, cancelled
    best_sequence BIGINT,                       -- the returned node, when finished
    error       TEXT,
    PRIMARY KEY (run_id, kind)
);

-- A candidate program: a node of a kind's tree.
CREATE TABLE learning_nodes (
    run_id      TEXT NOT NULL REFERENCES learning_runs(id) ON DELETE CASCADE,
    kind        TEXT NOT NULL,
    sequence    BIGINT NOT NULL,                -- insertion order within (run, kind), from 0
    parent      BIGINT,                         -- the refined node's sequence; NULL for a root
    source      TEXT,                           -- the program (NULL when no reply had code)
    explanation TEXT NOT NULL DEFAULT '',       -- the LLM's prose around the code
    outcome     TEXT NOT NULL,                  -- ok, or the last failure: compile_error, trapped, no_code, ...
    diagnostics TEXT NOT NULL DEFAULT '',       -- the last failure's message
    coverage    DOUBLE PRECISION,               -- both halves; NULL when it never ran
    train_coverage DOUBLE PRECISION,
    test_coverage DOUBLE PRECISION,
    test_log_likelihood DOUBLE PRECISION,       -- of the covered test samples, when exact
    exact       BOOLEAN NOT NULL DEFAULT FALSE, -- every condition enumerated exactly
    alpha       DOUBLE PRECISION NOT NULL,      -- Beta(alpha, beta), updated as children arrive
    beta        DOUBLE PRECISION NOT NULL,
    counterexamples TEXT NOT NULL DEFAULT '[]', -- JSON: the training conditions it fails, for its refinement prompt
    attempts    BIGINT NOT NULL,                -- exchanges it took (re-asks and bug fixes included)
    carried     BOOLEAN NOT NULL DEFAULT FALSE, -- copied from the run this one continues, re-scored on its data
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    -- (0004) The reading of the reply its source came from: see learning_exchanges.reading.
    reading     TEXT NOT NULL DEFAULT '[]',
    PRIMARY KEY (run_id, kind, sequence)
);

-- One prompt and its answer (or its failure), written before the answer is used.
CREATE TABLE learning_exchanges (
    run_id      TEXT NOT NULL REFERENCES learning_runs(id) ON DELETE CASCADE,
    kind        TEXT NOT NULL,
    sequence    BIGINT NOT NULL,                -- the node it builds
    attempt     BIGINT NOT NULL,                -- 0 for the first ask of that node
    purpose     TEXT NOT NULL,                  -- initial, refine, fix, reask
    prompt      TEXT NOT NULL,                  -- JSON array of chat messages {role, content}
    response    TEXT,                           -- NULL when it failed
    error       TEXT,                           -- the failure (timeout, HTTP status), without secrets
    proposer    TEXT NOT NULL,                  -- label of who answered
    model       TEXT NOT NULL DEFAULT '',
    prompt_tokens BIGINT,
    completion_tokens BIGINT,
    latency_ms  BIGINT NOT NULL DEFAULT 0,
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    -- (0004) What reading the LLM's reply changed before its code was validated (issue 14):
    -- items dropped because the domain's API defines them, imports of what is in scope, tests
    -- and `main`, earlier definitions of a name defined again, inherent impls on the API's types
    -- rewritten into a local trait, blocks that are not code. A JSON array of
    -- {action, item, line, reason} (`llm::reply::Change`); '[]' when nothing changed.
    reading     TEXT NOT NULL DEFAULT '[]',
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
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'))
);
CREATE INDEX model_sets_user ON model_sets(user_id);

-- ---------------------------------------------------------------------------------------------
-- 0003: programs submitted through the API: the source for one model kind of a domain, its
-- build outcome and its coverage report on the dataset it was scored against.
CREATE TABLE programs (
    id          TEXT PRIMARY KEY,               -- uuid
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    kind        TEXT NOT NULL,                  -- initial | transition | observation | reward
    source      TEXT NOT NULL,
    dataset_id  TEXT,                           -- NULL: scored on the domain's demonstrations
    outcome     TEXT NOT NULL,                  -- ok, or the failure kind (rejected, compile_error, ...)
    report      TEXT NOT NULL,                  -- JSON: coverage report or failure diagnostics
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'))
);
CREATE INDEX programs_user ON programs(user_id);

-- ---------------------------------------------------------------------------------------------
-- 0005: experiments (the paper's protocol: domains × methods × learning seeds × episodes), every
-- finished episode, the datasets and learning runs an experiment made, and every direct-LLM
-- exchange.
--
-- Resumption rests on keys: an episode is (experiment, domain, method, seed, episode) and is
-- stored when it has finished, before it counts; a direct-LLM exchange is (experiment, domain,
-- method, seed, episode, step, attempt) and is stored before its answer is used; a dataset or a
-- learning run the experiment made is recorded under its role, so a resumed experiment finds it
-- instead of making it again.

-- One experiment: its grid and settings (JSON), its proposer, its state.
CREATE TABLE experiments (
    id          TEXT PRIMARY KEY,               -- uuid
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    spec        TEXT NOT NULL,                  -- JSON: domains, methods, seeds, episodes, planner and learning settings, proposer
    proposer    TEXT NOT NULL,                  -- 'openai', 'scripted', 'replay' or 'none'
    proposer_label TEXT NOT NULL,               -- as shown, e.g. 'hand-written (scripted)'
    command     TEXT NOT NULL DEFAULT '',       -- the command line (or route) that started it
    state       TEXT NOT NULL DEFAULT 'queued', -- queued, running, succeeded, failed, cancelled
    error       TEXT,                           -- why it failed or stopped, for people
    wall_ms     BIGINT NOT NULL DEFAULT 0,      -- wall time of every drive so far
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    updated_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'))
);
CREATE INDEX experiments_user ON experiments(user_id);
CREATE INDEX experiments_state ON experiments(state);

-- One finished episode of one cell (domain, method, seed).
CREATE TABLE experiment_episodes (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    method      TEXT NOT NULL,
    seed        BIGINT NOT NULL,                -- the learning seed
    episode     BIGINT NOT NULL,                -- 0-based within the seed
    world_seed  BIGINT NOT NULL,                -- the same for every method at (domain, seed, episode)
    total_return DOUBLE PRECISION NOT NULL,
    discounted_return DOUBLE PRECISION NOT NULL,
    steps       BIGINT NOT NULL,
    success     BOOLEAN NOT NULL,
    random_actions BIGINT NOT NULL,             -- actions taken at random (belief lost, unseen history, unparsable answer)
    models      TEXT NOT NULL,                  -- what it acted with: 'oracle', 'random', 'behavior-cloning', or a model set digest
    model_set_id TEXT,                          -- the stored model set, when it planned with one
    llm_calls   BIGINT NOT NULL DEFAULT 0,
    tokens      BIGINT NOT NULL DEFAULT 0,
    failure     TEXT,                           -- a learned model that failed while running ends the episode with return 0
    initial_state TEXT NOT NULL,                -- JSON: the world's first state
    trajectory  TEXT,                           -- JSON steps, kept where later learning reads them (ours, ours-online)
    wall_ms     BIGINT NOT NULL DEFAULT 0,      -- the episode's wall time
    planner_ms  BIGINT NOT NULL DEFAULT 0,      -- of which in planner calls
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    PRIMARY KEY (experiment_id, domain, method, seed, episode)
);

-- A dataset an experiment made: the demonstrations of (domain, seed), or the episodes a method
-- learns from online.
CREATE TABLE experiment_datasets (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    seed        BIGINT NOT NULL,
    role        TEXT NOT NULL,                  -- 'demos', 'ours' (demos + its episodes), 'ours-online' (its episodes)
    dataset_id  TEXT NOT NULL REFERENCES datasets(id) ON DELETE CASCADE,
    PRIMARY KEY (experiment_id, domain, seed, role)
);

-- A learning run an experiment made, by its role: the offline run of (domain, seed), the tabular
-- baseline's, or the online run made after episode `after` of a method.
CREATE TABLE experiment_runs (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    seed        BIGINT NOT NULL,
    role        TEXT NOT NULL,                  -- 'offline', 'tabular', 'ours', 'ours-online'
    after       BIGINT NOT NULL,                -- -1 for a run made before the first episode
    run_id      TEXT NOT NULL REFERENCES learning_runs(id) ON DELETE CASCADE,
    wall_ms     BIGINT NOT NULL DEFAULT 0,      -- wall time spent learning it, building included
    PRIMARY KEY (experiment_id, domain, seed, role, after)
);

-- One direct-LLM prompt and its answer (or failure), stored before the answer is used.
CREATE TABLE experiment_exchanges (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    method      TEXT NOT NULL,
    seed        BIGINT NOT NULL,
    episode     BIGINT NOT NULL,
    step        BIGINT NOT NULL,
    attempt     BIGINT NOT NULL,                -- 0 for the first ask of the step
    prompt      TEXT NOT NULL,                  -- JSON array of chat messages {role, content}
    response    TEXT,                           -- NULL when it failed
    error       TEXT,
    proposer    TEXT NOT NULL,                  -- label of who answered
    model       TEXT NOT NULL DEFAULT '',
    prompt_tokens BIGINT,
    completion_tokens BIGINT,
    latency_ms  BIGINT NOT NULL DEFAULT 0,
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    PRIMARY KEY (experiment_id, domain, method, seed, episode, step, attempt)
);

-- ---------------------------------------------------------------------------------------------
-- 0008: the tabular baseline's tables an experiment counted, one row a (domain, kind): the counts
-- are evaluated natively (not as a generated program, which passes the limit on untrusted source
-- on the larger domains), so this row is the baseline's record: the table's size, its coverage
-- of the demonstrations' halves, and the time counting it took.
CREATE TABLE experiment_tables (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    kind        TEXT NOT NULL,                  -- 'initial', 'transition', 'observation', 'reward'
    digest      TEXT NOT NULL,                  -- the four tables' name, as results.csv names them
    conditions  BIGINT NOT NULL,
    entries     BIGINT NOT NULL,                -- distinct (condition, outcome) pairs
    samples     BIGINT NOT NULL,                -- training samples counted
    bytes       BIGINT NOT NULL,                -- bytes of the conditions and outcomes kept
    train_coverage DOUBLE PRECISION,
    test_coverage  DOUBLE PRECISION,
    wall_ms     BIGINT NOT NULL,                -- counting the four tables (the same in each row)
    PRIMARY KEY (experiment_id, domain, kind)
);
