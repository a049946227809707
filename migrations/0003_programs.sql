-- 0003: programs submitted through the API: the source for one model kind of a domain, its
-- build outcome and its coverage report on the dataset it was scored against.
-- (0002 is the learning tables.)

CREATE TABLE programs (
    id          TEXT PRIMARY KEY,               -- uuid
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    kind        TEXT NOT NULL,                  -- initial | transition | observation | reward
    source      TEXT NOT NULL,
    dataset_id  TEXT,                           -- NULL: scored on the domain's demonstrations
    outcome     TEXT NOT NULL,                  -- ok, or the failure kind (rejected, compile_error, ...)
    report      TEXT NOT NULL,                  -- JSON: coverage report or failure diagnostics
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX programs_user ON programs(user_id);
