-- 0003 (SQLite's 0011): the domains users register, kept in the database as well as in the
-- folder of the server that registered them, so that every server and worker on a shared
-- database finds them: a process that lacks a user's domain writes its folder from this row.
CREATE TABLE user_domains (
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    name        TEXT NOT NULL,
    files       TEXT NOT NULL,                  -- JSON: file name (domain.toml, api.rs, oracle.rs, expert.rs) → its text
    created_at  TEXT NOT NULL DEFAULT (to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')),
    PRIMARY KEY (user_id, name)
);
