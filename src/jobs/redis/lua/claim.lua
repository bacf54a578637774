-- ARGV: id, replica, max attempts, now (ms), delivered entry, TTL (ms), progress JSON,
-- error JSON when attempts run out, error JSON when it was cancelled meanwhile.
-- {token, attempt}: run it; {-1}: gone (ack the entry); {0}: nothing to do;
-- {-2, attempt}: failed, out of attempts; {-3}: cancelled.
local id = ARGV[1]
local s = redis.call('HGET', job, 'status')
if not s then return {-1} end
if is_final(s) then drop_entry(); return {0} end
if redis.call('HGET', job, 'entry') ~= ARGV[5] then
  redis.call('XACK', q, 'workers', ARGV[5])
  redis.call('XDEL', q, ARGV[5])
  return {0}
end
if redis.call('HGET', job, 'cancel') == '1' then
  final(id, 'cancelled', ARGV[9], '', ARGV[4], ARGV[6])
  return {-3}
end
local attempt = redis.call('HINCRBY', job, 'attempt', 1)
local token = redis.call('HINCRBY', job, 'token', 1)
if attempt > tonumber(ARGV[3]) then
  redis.call('HSET', job, 'attempt', attempt - 1)
  final(id, 'failed', ARGV[8], '', ARGV[4], ARGV[6])
  return {-2, attempt - 1}
end
move(id, s, 'running')
redis.call('HSET', job, 'replica', ARGV[2], 'started', ARGV[4], 'progress', ARGV[7])
bump(id)
return {token, attempt}
