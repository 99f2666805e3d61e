# The one autoscaler of the Deployment: KEDA creates and owns its HorizontalPodAutoscaler
# (keda-hpa-sylva). Do not add another HPA for this Deployment: two would fight.
# Replicas = the larger of the two triggers' proposals:
#   cpu:        average CPU of the sylva containers over their request (lavapipe renders on
#               the CPU, so a busy pod is a rendering pod);
#   prometheus: render jobs waiting (sylva_render_queue_depth, summed over the pods, the
#               peak of the last minute) per replica above `threshold`.
apiVersion: keda.sh/v1alpha1
kind: ScaledObject
metadata:
  name: sylva
  labels:
    app.kubernetes.io/part-of: sylva
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: sylva
  minReplicaCount: 2
  maxReplicaCount: 20
  pollingInterval: 15
  cooldownPeriod: 300
  advanced:
    horizontalPodAutoscalerConfig:
      behavior:
        scaleDown:
          stabilizationWindowSeconds: 300
          policies:
            - type: Pods
              value: 1
              periodSeconds: 60
  triggers:
    - type: cpu
      metricType: Utilization
      metadata:
        value: "70"
        containerName: sylva
    - type: prometheus
      metadata:
        serverAddress: http://prometheus-server.monitoring.svc.cluster.local
        query: sum(max_over_time(sylva_render_queue_depth{namespace="sylva"}[1m]))
        threshold: "2"
        activationThreshold: "0"
