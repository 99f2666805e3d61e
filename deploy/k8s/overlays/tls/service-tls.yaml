apiVersion: v1
kind: Service
metadata:
  name: sylva
spec:
  ports:
    - name: https
      port: 443
      targetPort: https
      protocol: TCP
