apiVersion: apps/v1
kind: Deployment
metadata:
  name: sylva
spec:
  template:
    spec:
      containers:
        - name: nginx
          ports:
            - name: https
              containerPort: 8443
              protocol: TCP
          volumeMounts:
            - name: nginx-tls-conf
              mountPath: /etc/nginx/sylva.d
              readOnly: true
            - name: nginx-tls
              mountPath: /etc/nginx/tls
              readOnly: true
      volumes:
        - name: nginx-tls-conf
          configMap:
            name: sylva-nginx-tls
        - name: nginx-tls
          secret:
            secretName: sylva-tls
