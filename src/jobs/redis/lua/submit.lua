-- ARGV: id, most unfinished jobs, kind, created (ms), spec JSON, arm JSON, progress JSON.
-- 1: queued; 0: too many unfinished jobs.
local id = ARGV[1]
if redis.call('ZCARD', st.queued) + redis.call('ZCARD', st.running) >= tonumber(ARGV[2]) then
  return 0
end
local seq = redis.call('INCR', seqkey)
local entry = redis.call('XADD', q, '*', 'id', id)
redis.call('HSET', job, 'id', id, 'kind', ARGV[3], 'status', 'queued', 'created', ARGV[4], 'spec', ARGV[5],
  'arm', ARGV[6], 'progress', ARGV[7], 'token', 0, 'attempt', 0, 'cancel', 0, 'rev', 1, 'seq', seq,
  'entry', entry, 'replica', '')
redis.call('ZADD', all, seq, id)
redis.call('ZADD', st.queued, seq, id)
return 1
