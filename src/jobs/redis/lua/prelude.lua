-- Shared by every job script. KEYS: job hash, queue stream, all-jobs set, finished-at set,
-- sequence counter, then the status sets queued, running, succeeded, failed, cancelled.
local job, q, all, done, seqkey = KEYS[1], KEYS[2], KEYS[3], KEYS[4], KEYS[5]
local st = {queued = KEYS[6], running = KEYS[7], succeeded = KEYS[8], failed = KEYS[9], cancelled = KEYS[10]}

local function is_final(s)
  return s == 'succeeded' or s == 'failed' or s == 'cancelled'
end

-- Moves the job between status sets and sets its status field.
local function move(id, from, to)
  local seq = redis.call('HGET', job, 'seq')
  if st[from] then redis.call('ZREM', st[from], id) end
  redis.call('ZADD', st[to], seq, id)
  redis.call('HSET', job, 'status', to)
end

-- Bumps the revision and tells every replica's event hub.
local function bump(id)
  local rev = redis.call('HINCRBY', job, 'rev', 1)
  redis.call('PUBLISH', '{eyrie}:ev:' .. id, rev)
  return rev
end

-- Acknowledges and deletes the job's stream entry.
local function drop_entry()
  local entry = redis.call('HGET', job, 'entry')
  if entry then
    redis.call('XACK', q, 'workers', entry)
    redis.call('XDEL', q, entry)
  end
end

-- Writes a final state once: status, error, result; leaves the queue; expires after the TTL.
local function final(id, status, err, result, now, ttl)
  move(id, redis.call('HGET', job, 'status'), status)
  redis.call('HSET', job, 'finished', now, 'error', err, 'result', result)
  drop_entry()
  redis.call('ZADD', done, now, id)
  redis.call('PEXPIRE', job, ttl)
  bump(id)
end
