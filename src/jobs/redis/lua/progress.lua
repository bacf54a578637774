-- ARGV: id, token, progress JSON. The new revision, or -1 when the token is stale.
if redis.call('HGET', job, 'token') ~= ARGV[2] or redis.call('HGET', job, 'status') ~= 'running' then
  return -1
end
redis.call('HSET', job, 'progress', ARGV[3])
return bump(ARGV[1])
