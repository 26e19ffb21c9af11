# The merge of the shards of k8s-sweep-job.yaml (docs/cluster.md). Kubernetes has no
# dependency between Jobs: apply this when the sweep Job is complete,
#   kubectl wait --for=condition=complete --timeout=24h job/sdu-sweep \
#     && kubectl apply -f k8s-merge-job.yaml
# It refuses (exit 2, naming them) missing, duplicate, interrupted or truncated shards.
# `--out /shards/all.parquet` writes the sweep as Apache Parquet instead: the file of the
# unsharded `sdu sweep … --out all.parquet`, byte for byte.
apiVersion: batch/v1
kind: Job
metadata:
  name: sdu-sweep-merge
spec:
  backoffLimit: 0                     # a refused merge is a finding, not a flake
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: sdu:0.1.0
          command: ["/bin/sh", "-c"]
          args:
            - sdu sweep merge /shards/shard-*.csv --out /shards/all.csv
          resources:
            requests: {cpu: "1", memory: 64Mi}
            limits: {memory: 512Mi}   # ≈ 5 MB + 80 kB per shard file
          volumeMounts:
            - name: shards
              mountPath: /shards
      volumes:
        - name: shards
          persistentVolumeClaim:
            claimName: sdu-sweep-shards
