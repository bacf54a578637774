-- ARGV: cutoff (ms). Drops the index entries of jobs finished before the cutoff (their hashes
-- expire by themselves). Returns how many went.
local ids = redis.call('ZRANGEBYSCORE', done, '-inf', ARGV[1], 'LIMIT', 0, 1000)
for _, id in ipairs(ids) do
  redis.call('ZREM', all, id)
  for _, key in pairs(st) do redis.call('ZREM', key, id) end
  redis.call('ZREM', done, id)
end
return #ids
