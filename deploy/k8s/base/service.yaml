# Clients reach the nginx sidecars of the ready pods; Sylva's own port is not in the Service.
apiVersion: v1
kind: Service
metadata:
  name: sylva
  labels:
    app.kubernetes.io/name: sylva
    app.kubernetes.io/part-of: sylva
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: sylva
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
