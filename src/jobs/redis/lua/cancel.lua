-- ARGV: id, now (ms), TTL (ms), error JSON.
-- -1: unknown; 0: already final; 1: cancelled (it was queued); 2: flagged (it runs somewhere).
local id = ARGV[1]
local s = redis.call('HGET', job, 'status')
if not s then return -1 end
if is_final(s) then return 0 end
if s == 'queued' then
  final(id, 'cancelled', ARGV[4], '', ARGV[2], ARGV[3])
  return 1
end
redis.call('HSET', job, 'cancel', 1)
redis.call('PUBLISH', '{eyrie}:cancel', id)
return 2
