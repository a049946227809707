-- 0005: experiments (the paper's protocol: domains × methods × learning seeds × episodes), every
-- finished episode, the datasets and learning runs an experiment made, and every direct-LLM
-- exchange. Never edit once landed; add a new numbered file instead.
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
    wall_ms     INTEGER NOT NULL DEFAULT 0,     -- wall time of every drive so far
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    updated_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX experiments_user ON experiments(user_id);
CREATE INDEX experiments_state ON experiments(state);

-- One finished episode of one cell (domain, method, seed).
CREATE TABLE experiment_episodes (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    method      TEXT NOT NULL,
    seed        INTEGER NOT NULL,               -- the learning seed
    episode     INTEGER NOT NULL,               -- 0-based within the seed
    world_seed  INTEGER NOT NULL,               -- the same for every method at (domain, seed, episode)
    total_return REAL NOT NULL,
    discounted_return REAL NOT NULL,
    steps       INTEGER NOT NULL,
    success     INTEGER NOT NULL,
    random_actions INTEGER NOT NULL,            -- actions taken at random (belief lost, unseen history, unparsable answer)
    models      TEXT NOT NULL,                  -- what it acted with: 'oracle', 'random', 'behavior-cloning', or a model set digest
    model_set_id TEXT,                          -- the stored model set, when it planned with one
    llm_calls   INTEGER NOT NULL DEFAULT 0,
    tokens      INTEGER NOT NULL DEFAULT 0,
    failure     TEXT,                           -- a learned model that failed while running ends the episode with return 0
    initial_state TEXT NOT NULL,                -- JSON: the world's first state
    trajectory  TEXT,                           -- JSON steps, kept where later learning reads them (ours, ours-online)
    wall_ms     INTEGER NOT NULL DEFAULT 0,     -- the episode's wall time
    planner_ms  INTEGER NOT NULL DEFAULT 0,     -- of which in planner calls
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    PRIMARY KEY (experiment_id, domain, method, seed, episode)
);

-- A dataset an experiment made: the demonstrations of (domain, seed), or the episodes a method
-- learns from online.
CREATE TABLE experiment_datasets (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    seed        INTEGER NOT NULL,
    role        TEXT NOT NULL,                  -- 'demos', 'ours' (demos + its episodes), 'ours-online' (its episodes)
    dataset_id  TEXT NOT NULL REFERENCES datasets(id) ON DELETE CASCADE,
    PRIMARY KEY (experiment_id, domain, seed, role)
);

-- A learning run an experiment made, by its role: the offline run of (domain, seed), the tabular
-- baseline's, or the online run made after episode `after` of a method.
CREATE TABLE experiment_runs (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    seed        INTEGER NOT NULL,
    role        TEXT NOT NULL,                  -- 'offline', 'tabular', 'ours', 'ours-online'
    after       INTEGER NOT NULL,               -- -1 for a run made before the first episode
    run_id      TEXT NOT NULL REFERENCES learning_runs(id) ON DELETE CASCADE,
    wall_ms     INTEGER NOT NULL DEFAULT 0,     -- wall time spent learning it, building included
    PRIMARY KEY (experiment_id, domain, seed, role, after)
);

-- One direct-LLM prompt and its answer (or failure), stored before the answer is used.
CREATE TABLE experiment_exchanges (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    method      TEXT NOT NULL,
    seed        INTEGER NOT NULL,
    episode     INTEGER NOT NULL,
    step        INTEGER NOT NULL,
    attempt     INTEGER NOT NULL,               -- 0 for the first ask of the step
    prompt      TEXT NOT NULL,                  -- JSON array of chat messages {role, content}
    response    TEXT,                           -- NULL when it failed
    error       TEXT,
    proposer    TEXT NOT NULL,                  -- label of who answered
    model       TEXT NOT NULL DEFAULT '',
    prompt_tokens INTEGER,
    completion_tokens INTEGER,
    latency_ms  INTEGER NOT NULL DEFAULT 0,
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    PRIMARY KEY (experiment_id, domain, method, seed, episode, step, attempt)
);
