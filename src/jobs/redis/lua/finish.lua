-- ARGV: id, token, status, result JSON, error JSON, now (ms), TTL (ms), progress JSON.
-- 1: written; 0: already final (nothing done); -1: stale token or gone (nothing written).
local s = redis.call('HGET', job, 'status')
if not s then return -1 end
if is_final(s) then return 0 end
if redis.call('HGET', job, 'token') ~= ARGV[2] then return -1 end
redis.call('HSET', job, 'progress', ARGV[8])
final(ARGV[1], ARGV[3], ARGV[5], ARGV[4], ARGV[6], ARGV[7])
return 1
