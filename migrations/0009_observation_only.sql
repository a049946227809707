-- 0009: datasets of what an agent saw. An observation-only dataset's episodes are steps
-- {action, observation, reward, done} without `state` and `next_state` (a real robot rarely
-- has its true states); they are scored by their evidence, not by coverage, and learned from
-- jointly. Every dataset before this one held full demonstrations.
ALTER TABLE datasets ADD COLUMN observation_only INTEGER NOT NULL DEFAULT 0;
