# Only the proxy and the metrics port take connections; Sylva's API port (8081) is reached
# through nginx on 127.0.0.1 (and by the kubelet's probes).
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: sylva
  labels:
    app.kubernetes.io/part-of: sylva
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: sylva
  policyTypes:
    - Ingress
  ingress:
    - ports:
        - port: http
          protocol: TCP
        - port: metrics
          protocol: TCP
