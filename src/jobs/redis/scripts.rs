//! The Lua scripts that change a job atomically: each is the shared prelude plus its body, and
//! takes the keys of [`super::keys::script_keys`].

use std::sync::LazyLock;

use redis::Script;

use super::keys::script_keys;
use crate::jobs::model::JobId;

const PRELUDE: &str = include_str!("lua/prelude.lua");

fn script(body: &str) -> Script {
    Script::new(&format!("{PRELUDE}\n{body}"))
}

/// Submit: write the hash, index it, `XADD`; refuses past the cap of unfinished jobs.
pub static SUBMIT: LazyLock<Script> = LazyLock::new(|| script(include_str!("lua/submit.lua")));
/// Claim: bump token and attempt, mark running on this replica, or fail past the attempts.
pub static CLAIM: LazyLock<Script> = LazyLock::new(|| script(include_str!("lua/claim.lua")));
/// Heartbeat: check the token, reset the entry's idle time, return the cancel flag.
pub static HEARTBEAT: LazyLock<Script> = LazyLock::new(|| script(include_str!("lua/heartbeat.lua")));
/// Progress: token-checked write with a new revision, published.
pub static PROGRESS: LazyLock<Script> = LazyLock::new(|| script(include_str!("lua/progress.lua")));
/// Finish: token-checked final state, once; acknowledges and expires the job.
pub static FINISH: LazyLock<Script> = LazyLock::new(|| script(include_str!("lua/finish.lua")));
/// Cancel: a queued job at once, a running one by flag and broadcast.
pub static CANCEL: LazyLock<Script> = LazyLock::new(|| script(include_str!("lua/cancel.lua")));
/// Release: hand a running job back to the queue (shutdown).
pub static RELEASE: LazyLock<Script> = LazyLock::new(|| script(include_str!("lua/release.lua")));
/// Evict: drop the index entries of jobs past their TTL.
pub static EVICT: LazyLock<Script> = LazyLock::new(|| script(include_str!("lua/evict.lua")));

/// An invocation of `script` on job `id`'s keys with `args`.
pub fn invocation<'a>(script: &'a Script, id: JobId, args: &[&str]) -> redis::ScriptInvocation<'a> {
    let mut call = script.prepare_invoke();
    for key in script_keys(id) {
        call.key(key);
    }
    for arg in args {
        call.arg(*arg);
    }
    call
}
