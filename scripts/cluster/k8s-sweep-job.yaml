# A sharded `sdu sweep` as a Kubernetes Indexed Job (docs/cluster.md): N pods, one shard each
# (`--shard auto/N`: the shard from JOB_COMPLETION_INDEX, 0-based), writing
# /shards/shard-<index + 1>.csv on a volume every pod mounts. N appears twice: in
# `completions` and in `auto/N`; keep them equal (a pod whose index is not below N refuses,
# exit 2, and fails the Job; with fewer completions the merge names the missing shards).
# The image is any image with /bin/sh and the `sdu` binary on PATH (it needs only glibc).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: sdu-sweep-shards
spec:
  accessModes: [ReadWriteMany]        # every pod writes, on any node: NFS, CephFS, EFS, …
  resources:
    requests:
      storage: 10Gi                   # 10^7 rows ≈ 3.6 GB of shards + 3.6 GB merged
---
apiVersion: batch/v1
kind: Job
metadata:
  name: sdu-sweep
spec:
  completionMode: Indexed
  completions: 100                    # N
  parallelism: 50                     # pods at once (the cluster's share for this sweep)
  backoffLimitPerIndex: 2             # retry a failed shard twice (Kubernetes >= 1.29)
  podFailurePolicy:
    rules:
      - action: FailJob               # bad input: every pod would refuse the same way
        onExitCodes:
          containerName: shard
          operator: In
          values: [2]
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: sdu:0.1.0
          command: ["/bin/sh", "-c"]
          args:
            - |
              sdu sweep --concept oleo --random 10000000 --seed 1 \
                --param strut.oleo.orifice_radius_m=0.002..0.01:2 \
                --threads 1 --no-progress --shard auto/100 \
                --out "/shards/shard-$((JOB_COMPLETION_INDEX + 1)).csv"
              rc=$?
              # 1: some runs failed, each row says why; the shard is complete.
              if [ "$rc" -eq 1 ]; then rc=0; fi
              exit "$rc"
          resources:
            requests: {cpu: "1", memory: 64Mi}
            limits: {memory: 256Mi}
          volumeMounts:
            - name: shards
              mountPath: /shards
      volumes:
        - name: shards
          persistentVolumeClaim:
            claimName: sdu-sweep-shards
