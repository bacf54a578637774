//! Registered arms in Redis, shared by every replica and kept across restarts: the arm as
//! registered (JSON) in one hash, its revision (bumped on every write) in another, both changed
//! by one script so that the count bound and the revision hold under concurrent writes.

use std::sync::LazyLock;
use std::time::Duration;

use redis::Script;
use redis::aio::{ConnectionManager, ConnectionManagerConfig};

use super::keys::PREFIX;

/// How long a request to Redis may take before it counts as a failure.
const ARM_TIMEOUT: Duration = Duration::from_secs(5);

/// Put: replace (1), add below the cap (0), or refuse at the cap (-1); bumps the revision.
static PUT: LazyLock<Script> = LazyLock::new(|| {
    Script::new(
        r"
local exists = redis.call('HEXISTS', KEYS[1], ARGV[1]) == 1
if not exists and redis.call('HLEN', KEYS[1]) >= tonumber(ARGV[3]) then return -1 end
redis.call('HSET', KEYS[1], ARGV[1], ARGV[2])
redis.call('HINCRBY', KEYS[2], ARGV[1], 1)
if exists then return 1 else return 0 end
",
    )
});

/// The hash of arms by name (JSON).
fn arms_key() -> String {
    format!("{PREFIX}arms")
}

/// The hash of arm revisions by name.
fn revs_key() -> String {
    format!("{PREFIX}arm-rev")
}

/// Outcome of a put.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PutOutcome {
    /// A new name.
    Added,
    /// An arm of that name was replaced.
    Replaced,
    /// The store holds the most arms already.
    Full,
}

/// The arm hashes of one Redis.
#[derive(Clone)]
pub struct RedisArms {
    conn: ConnectionManager,
}

impl std::fmt::Debug for RedisArms {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("RedisArms")
    }
}

impl RedisArms {
    /// Connects to `url` (the `--store` URL).
    pub async fn connect(url: &str) -> Result<Self, String> {
        let client = redis::Client::open(url).map_err(|e| format!("--store: {e}"))?;
        let config = ConnectionManagerConfig::new()
            .set_response_timeout(Some(ARM_TIMEOUT))
            .set_connection_timeout(Some(Duration::from_secs(1)))
            .set_number_of_retries(1);
        let conn = ConnectionManager::new_with_config(client, config)
            .await
            .map_err(|e| format!("cannot reach Redis at the --store URL: {e}"))?;
        Ok(Self { conn })
    }

    /// Stores `json` as `name` unless the store holds `max` other arms.
    pub async fn put(&self, name: &str, json: &str, max: usize) -> redis::RedisResult<PutOutcome> {
        let mut conn = self.conn.clone();
        let outcome: i64 =
            PUT.key(arms_key()).key(revs_key()).arg(name).arg(json).arg(max).invoke_async(&mut conn).await?;
        Ok(match outcome {
            1 => PutOutcome::Replaced,
            0 => PutOutcome::Added,
            _ => PutOutcome::Full,
        })
    }

    /// The revision of `name` (`None` when it is not registered).
    pub async fn revision(&self, name: &str) -> redis::RedisResult<Option<u64>> {
        let mut conn = self.conn.clone();
        redis::cmd("HGET").arg(revs_key()).arg(name).query_async(&mut conn).await
    }

    /// The arm `name` as JSON, with its revision.
    pub async fn get(&self, name: &str) -> redis::RedisResult<Option<(u64, String)>> {
        let mut conn = self.conn.clone();
        let (rev, json): (Option<u64>, Option<String>) = redis::pipe()
            .atomic()
            .cmd("HGET")
            .arg(revs_key())
            .arg(name)
            .cmd("HGET")
            .arg(arms_key())
            .arg(name)
            .query_async(&mut conn)
            .await?;
        Ok(json.map(|j| (rev.unwrap_or(0), j)))
    }

    /// Removes `name`; true when it was there.
    pub async fn delete(&self, name: &str) -> redis::RedisResult<bool> {
        let mut conn = self.conn.clone();
        let (removed, _): (u64, u64) = redis::pipe()
            .atomic()
            .cmd("HDEL")
            .arg(arms_key())
            .arg(name)
            .cmd("HDEL")
            .arg(revs_key())
            .arg(name)
            .query_async(&mut conn)
            .await?;
        Ok(removed > 0)
    }

    /// Every registered name.
    pub async fn names(&self) -> redis::RedisResult<Vec<String>> {
        let mut conn = self.conn.clone();
        redis::cmd("HKEYS").arg(arms_key()).query_async(&mut conn).await
    }
}
