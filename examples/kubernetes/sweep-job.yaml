# A twirl sweep as a Kubernetes Indexed Job: one pod a shard, 4 shards. The Job
# controller gives each pod JOB_COMPLETION_INDEX (0..3), which `twirl sweep` reads as
# its shard index; --shards must equal `completions`. Each pod writes
# /results/shard-<index> on a shared volume; once all succeed, merge them there:
#   twirl sweep merge /results/shard-* --out /results/merged
#
# Not run on a cluster here: crates/twirl-cli/tests/kubernetes_example.rs checks this
# wiring and runs its command line with twirl. To use it, build and push the image
# (examples/kubernetes/Dockerfile; registry.example.com is a placeholder), put the spec
# in a ConfigMap and provide a ReadWriteMany claim for the results:
#   kubectl create configmap twirl-sweep-spec --from-file=sweep.toml
#   kubectl apply -f examples/kubernetes/sweep-job.yaml
# A pod that is restarted resumes its shard from the rows already on the volume.
apiVersion: batch/v1
kind: Job
metadata:
  name: twirl-sweep
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 8
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          image: registry.example.com/twirl:latest
          command: ["sh", "-c"]
          args:
            - exec twirl sweep --spec /spec/sweep.toml --out "/results/shard-$JOB_COMPLETION_INDEX" --shards 4 --jobs 1
          resources:
            requests:
              cpu: "1"
            limits:
              cpu: "1"
          volumeMounts:
            - name: spec
              mountPath: /spec
              readOnly: true
            - name: results
              mountPath: /results
      volumes:
        - name: spec
          configMap:
            name: twirl-sweep-spec
        - name: results
          persistentVolumeClaim:
            claimName: twirl-sweep-results
