# A 262144 x 262144 marble texture rendered into one Zarr v3 store by 64 pods.
#
# Each pod is one completion index of an Indexed Job and renders the chunks k of the
# 4096 x 4096 chunk grid with k mod 64 = index (`--shard $JOB_COMPLETION_INDEX/64`); the
# shards need no coordination and may run in any order, retried independently. The store
# lives on a volume every pod mounts (ReadWriteMany, e.g. NFS, CephFS or a CSI driver for an
# object store). When the Job completes, check the store:
#
#   kubectl apply -f deploy/kubernetes-indexed-job.yaml
#   kubectl wait --for=condition=complete job/proctex-marble --timeout=24h
#   kubectl run verify --rm -it --image=$IMAGE --overrides=... -- proctex zarr-verify /data/marble.zarr
#
# The image only needs the `proctex` binary (`cargo build --release`, copied into any
# minimal base image).
apiVersion: batch/v1
kind: Job
metadata:
  name: proctex-marble
spec:
  completionMode: Indexed
  completions: 64
  parallelism: 16
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: render
          image: registry.example.com/proctex:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              proctex render marble -o /data/marble.zarr
              --size 262144x262144 --chunk 4096
              --shard "${JOB_COMPLETION_INDEX}/64" --quiet
          resources:
            requests: { cpu: "4", memory: "2Gi" }
            limits: { cpu: "4", memory: "2Gi" }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: proctex-data
