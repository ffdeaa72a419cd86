# A sharded `wivi sweep` on Kubernetes, as documentation: no cluster was available to test it
# (the Slurm version, deploy/slurm/, is tested on a one-node Slurm). Three Jobs on one
# ReadWriteMany volume (the run directory, shared like a cluster's /shared):
#   1. wivi-sweep-train:  the survey and training every point needs (--train-only);
#   2. wivi-sweep-shards: an Indexed Job, completions = parallelism = N; pod I (its
#      JOB_COMPLETION_INDEX, 0-based) runs shard I+1 of N;
#   3. wivi-sweep-merge:  `wivi sweep merge` once every shard succeeded.
# Kubernetes has no dependency between Jobs: apply them in order and wait for each, e.g.
#   kubectl apply -f sweep-job.yaml -l step=train
#   kubectl wait --for=condition=complete --timeout=24h job/wivi-sweep-train
#   kubectl apply -f sweep-job.yaml -l step=shards
#   kubectl wait --for=condition=complete --timeout=72h job/wivi-sweep-shards
#   kubectl apply -f sweep-job.yaml -l step=merge
# (or an Argo Workflow / a Kueue pipeline doing the same). A pod that fails is retried up to
# backoffLimitPerIndex times for its own index; a retried shard keeps the points its file
# already has. N (here 100) must be the same in `completions`, `parallelism` and the shard
# argument; the sweep's flags must be the same in all three Jobs. The image is any image with
# the wivi binary, the repository's scenes/ and scenarios/ (the working directory), and
# Mesa's lavapipe (libvulkan1, mesa-vulkan-drivers) for the camera.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: wivi-runs
  labels: {step: train}
spec:
  accessModes: [ReadWriteMany]   # every pod writes into the same run directory
  resources:
    requests: {storage: 200Gi}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: wivi-sweep-train
  labels: {step: train}
spec:
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: train
          image: registry.example.org/wivi:0.1.0
          workingDir: /opt/wivi
          command: [wivi, --threads, "4", sweep, --out, /runs/three-months, --train-only,
                    --remove, "0,1,2,4,8", --move, "0,1,2,4,8", --replace, "0,1,2,4,8",
                    --power, "0,3,6,10,15", --light, "day,night,off", --people, "0,5,10,20,40",
                    --ap-change, "0,0.25,0.5,0.75,1", --seeds, "20"]
          resources:
            requests: {cpu: "4", memory: 4Gi}
            limits: {memory: 4Gi}
          volumeMounts: [{name: runs, mountPath: /runs}]
      volumes: [{name: runs, persistentVolumeClaim: {claimName: wivi-runs}}]
---
apiVersion: batch/v1
kind: Job
metadata:
  name: wivi-sweep-shards
  labels: {step: shards}
spec:
  completionMode: Indexed
  completions: 100
  parallelism: 100
  backoffLimitPerIndex: 2        # Kubernetes ≥ 1.29: a failing shard is retried alone
  maxFailedIndexes: 10
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example.org/wivi:0.1.0
          workingDir: /opt/wivi
          command: [sh, -c]
          # JOB_COMPLETION_INDEX is 0-based, shards are 1-based.
          args:
            - >-
              exec wivi --threads 1 sweep --out /runs/three-months
              --shard $((JOB_COMPLETION_INDEX + 1))/100
              --remove 0,1,2,4,8 --move 0,1,2,4,8 --replace 0,1,2,4,8
              --power 0,3,6,10,15 --light day,night,off --people 0,5,10,20,40
              --ap-change 0,0.25,0.5,0.75,1 --seeds 20
          resources:
            requests: {cpu: "1", memory: 2Gi}
            limits: {memory: 2Gi}
          volumeMounts: [{name: runs, mountPath: /runs}]
      volumes: [{name: runs, persistentVolumeClaim: {claimName: wivi-runs}}]
---
apiVersion: batch/v1
kind: Job
metadata:
  name: wivi-sweep-merge
  labels: {step: merge}
spec:
  backoffLimit: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.org/wivi:0.1.0
          workingDir: /opt/wivi
          command: [wivi, sweep, merge, /runs/three-months/sweep]
          resources:
            requests: {cpu: "1", memory: 1Gi}
          volumeMounts: [{name: runs, mountPath: /runs}]
      volumes: [{name: runs, persistentVolumeClaim: {claimName: wivi-runs}}]
