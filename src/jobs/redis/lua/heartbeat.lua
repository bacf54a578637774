-- ARGV: token, consumer. Resets the entry's idle time (the lease) when the token still holds.
-- -1: the lease is lost; 0: keep going; 1: cancel requested.
if redis.call('HGET', job, 'token') ~= ARGV[1] or redis.call('HGET', job, 'status') ~= 'running' then
  return -1
end
redis.call('XCLAIM', q, 'workers', ARGV[2], 0, redis.call('HGET', job, 'entry'), 'JUSTID')
return tonumber(redis.call('HGET', job, 'cancel'))
