# UNTESTED HERE (no Kubernetes cluster on the machine rayrobust is developed on): the same
# campaign as dist/slurm/submit.sh, as a Kubernetes Indexed Job of N shards and a merge.
# Each pod runs shard JOB_COMPLETION_INDEX + 1 of N into a volume every pod mounts; when the
# Job has completed, run the merge Job below (kubectl wait --for=condition=complete
# job/rayrobust-shards, then kubectl apply the second document).
# Set the image (one with rayrobust built, e.g. from this repository's Debian 12 build), the
# claim name of a ReadWriteMany volume, N in both `completions` and the command, and the
# campaign's flags (the same in every pod).
apiVersion: batch/v1
kind: Job
metadata:
  name: rayrobust-shards
spec:
  completionMode: Indexed
  completions: 8          # N
  parallelism: 8
  backoffLimitPerIndex: 2 # a failed shard is retried alone (Kubernetes 1.28+)
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: rayrobust:latest
          resources:
            requests: {cpu: "2", memory: 2Gi}
          command: ["/bin/bash", "-c"]
          args:
            - |
              set -euo pipefail
              i=$((JOB_COMPLETION_INDEX + 1)); n=8
              dir=/results/shards/$i
              if [ -f "$dir/.checkpoint/campaign.json" ]; then
                exec rayrobust run --resume "$dir" --threads 2 -q
              fi
              exec rayrobust run --seed 1 --shard "$i/$n" --threads 2 -q -o "$dir"
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: rayrobust-results}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: rayrobust-merge
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: rayrobust:latest
          command: ["/bin/bash", "-c"]
          args:
            - |
              set -euo pipefail
              n=8
              rayrobust merge $(seq -f '/results/shards/%g' 1 "$n") -o /results
              rayrobust report /results
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: rayrobust-results}
