-- 0001: the service's first tables: users and their bearer tokens, datasets of episodes,
-- planning sessions and their steps. Never edit once landed; add a new numbered file instead.

-- A person (or script) using the service. Every stored resource belongs to one.
CREATE TABLE users (
    id          TEXT PRIMARY KEY,               -- uuid
    name        TEXT NOT NULL UNIQUE,
    is_admin    INTEGER NOT NULL DEFAULT 0,
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

-- Bearer tokens: only the SHA-256 of the token is stored; the token is printed once.
CREATE TABLE tokens (
    hash        TEXT PRIMARY KEY,               -- hex SHA-256 of the token
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    revoked_at  TEXT
);
CREATE INDEX tokens_user ON tokens(user_id);

-- A dataset of episodes for one domain.
CREATE TABLE datasets (
    id          TEXT PRIMARY KEY,               -- uuid
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    name        TEXT NOT NULL,
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX datasets_user ON datasets(user_id);

-- One episode of a dataset: its steps as the JSON list the demos format uses.
CREATE TABLE episodes (
    dataset_id  TEXT NOT NULL REFERENCES datasets(id) ON DELETE CASCADE,
    position    INTEGER NOT NULL,               -- 0-based order within the dataset
    steps       TEXT NOT NULL,                  -- JSON array of {state, action, observation, reward, done, next_state}
    source      TEXT NOT NULL DEFAULT 'upload', -- 'upload', 'demos', or 'session:<id>'
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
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
    seed        INTEGER NOT NULL,
    world_seed  INTEGER,                        -- NULL: no simulated world
    world_state BLOB,                           -- the world's true state (canonical bytes)
    belief      BLOB NOT NULL,                  -- postcard of [(state bytes, weight)]
    steps       INTEGER NOT NULL DEFAULT 0,
    done        INTEGER NOT NULL DEFAULT 0,
    rejuvenations_left INTEGER NOT NULL,
    closed_at   TEXT,
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    updated_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX sessions_user ON sessions(user_id);

-- One step of a session, appended in the same transaction that updates the session's belief.
CREATE TABLE session_steps (
    session_id  TEXT NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
    position    INTEGER NOT NULL,
    record      TEXT NOT NULL,                  -- JSON: action, observation, reward, done, filter report
    PRIMARY KEY (session_id, position)
);
