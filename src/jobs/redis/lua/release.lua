-- ARGV: id, token. Hands a running job back to the queue (shutdown): a new token fences the
-- old run, a new entry lets any replica take it at once. 1: released; 0/-1: not ours.
local id = ARGV[1]
if redis.call('HGET', job, 'token') ~= ARGV[2] then return -1 end
if redis.call('HGET', job, 'status') ~= 'running' then return 0 end
drop_entry()
local entry = redis.call('XADD', q, '*', 'id', id)
redis.call('HINCRBY', job, 'token', 1)
redis.call('HSET', job, 'entry', entry)
move(id, 'running', 'queued')
bump(id)
return 1
