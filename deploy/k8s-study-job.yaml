# A study spread over a Kubernetes Indexed Job: one pod per shard
# (JOB_COMPLETION_INDEX is the shard index), all writing to one shared
# volume; then a merge Job once the first has completed:
#
#   kubectl apply -f deploy/k8s-study-job.yaml -l part=shards
#   kubectl wait --for=condition=complete job/gne-study --timeout=4h
#   kubectl apply -f deploy/k8s-study-job.yaml -l part=merge
#
# The image is any image with the `gne` binary at /usr/local/bin/gne (built
# with `cargo build --release -p gne-examples --bin gne`). A pod that is
# evicted restarts and resumes its shard from the store on the volume.
apiVersion: batch/v1
kind: Job
metadata:
  name: gne-study
  labels: { part: shards }
spec:
  completionMode: Indexed
  completions: 16          # the number of shards
  parallelism: 16
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: gne:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              gne study --scenario paper --races 10000 --seed 0
              --shard "${JOB_COMPLETION_INDEX}/16"
              --jobs 2 --out "/results/shard-${JOB_COMPLETION_INDEX}" --json
              > "/results/shard-${JOB_COMPLETION_INDEX}.json"
          resources:
            requests: { cpu: "2", memory: 512Mi }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: gne-results }
---
apiVersion: batch/v1
kind: Job
metadata:
  name: gne-study-merge
  labels: { part: merge }
spec:
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: merge
          image: gne:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              gne merge $(for i in $(seq 0 15); do printf '/results/shard-%s ' "$i"; done)
              --out /results/merged --json > /results/summary.json
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: gne-results }
